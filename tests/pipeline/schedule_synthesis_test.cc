#include "cdpm/design/schedule_synthesis.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

#include "cdpm/design/closed_loop.h"
#include "cdpm/design/closed_loop_criteria.h"
#include "cdpm/design/fe_model.h"
#include "cdpm/design/version.h"
#include "cdpm/runtime/gain_schedule.h"
#include "cdpm/runtime/input_error.h"

namespace cdpm {
namespace {

// Few samples and no tie-break phase (the second, min-norm run of max-damping) keep the test
// short; the paper case's full design runs in the benchmark and `make schedules`.
DesignOptions SmallDesign(int samples = 6) {
  DesignOptions options;
  options.samples = samples;
  options.synthesis.tie_tolerance = 0.0;
  options.date = "2026-01-01T00:00:00Z";  // everything else is deterministic
  return options;
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(ScheduleSynthesis, SampleTimesDoNotRepeatThePeriodicEnd) {
  const std::vector<double> circle = SampleTimes(PaperCircle(), 40);
  ASSERT_EQ(circle.size(), 40u);
  EXPECT_EQ(circle.front(), 0.0);
  EXPECT_DOUBLE_EQ(circle.back(), 10.0 * 39 / 40);
  const std::vector<double> line =
      SampleTimes(Trajectory::Line({0, 0, 0}, {1, 0, 0}, 4.0), 5);
  EXPECT_EQ(line, (std::vector<double>{0.0, 1.0, 2.0, 3.0, 4.0}));
}

TEST(ScheduleSynthesis, OptionsAreValidatedNamingTheField) {
  DesignOptions options;
  options.samples = 1;
  EXPECT_EQ(ErrorOf([&] { options.Validate(); }), "design.samples = 1: must be >= 2");
  options = DesignOptions();
  options.threads = 0;
  EXPECT_EQ(ErrorOf([&] { options.Validate(); }), "design.threads = 0: must be >= 1");
  options = DesignOptions();
  options.structural_beta = -1.0;
  EXPECT_EQ(ErrorOf([&] { options.Validate(); }),
            "design.structural_beta = -1: must be a finite number >= 0");
  // Infeasible bounds are the synthesis options' own rule, reported before any work.
  options = DesignOptions();
  options.synthesis.leak_min = 2.0;
  options.synthesis.leak_max = 1.0;
  const std::string message = ErrorOf([&] { DesignSchedule(PaperRobot(), PaperCircle(), options); });
  EXPECT_NE(message.find("synthesis.leak"), std::string::npos) << message;
}

// The paper case with few samples: figures recomputed independently, one continuous branch,
// the structural damping assumption stated and recorded.
class PaperCaseDesign : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    design_ = new ScheduleDesign(DesignSchedule(PaperRobot(), PaperCircle(), SmallDesign()));
  }
  static void TearDownTestSuite() { delete design_; }
  static ScheduleDesign* design_;
};
ScheduleDesign* PaperCaseDesign::design_ = nullptr;

TEST_F(PaperCaseDesign, MeetsTheGoalsConstraintsAtAndBetweenSamples) {
  const ScheduleDesign& d = *design_;
  for (const std::string& f : d.failures) ADD_FAILURE() << f;
  ASSERT_EQ(d.samples.size(), 6u);
  // The validation's points in every interval; periodic: the last interval wraps to sample 0.
  ASSERT_EQ(d.midpoints.size(), 6u * kPointsBetweenSamples);
  for (const SampleDesign& s : d.samples) {
    EXPECT_TRUE(s.figures.stable) << s.s;
    EXPECT_LT(s.figures.spectral_abscissa, 0.0) << s.s;
    EXPECT_GE(s.figures.min_ee_decay, 0.5 * (1 - 1e-6)) << s.s;  // decay_min, max-damping
    EXPECT_GT(s.figures.num_ee_modes, 0) << s.s;
  }
  for (const MidpointCheck& m : d.midpoints) EXPECT_TRUE(m.figures.stable) << m.s;
}

TEST_F(PaperCaseDesign, FiguresAreRecomputedFromAFreshLinearisation) {
  const ScheduleDesign& d = *design_;
  const FeModel model(PaperRobot());
  const GainSchedule schedule = GainSchedule::FromData(d.schedule);
  for (int k = 0; k < schedule.num_samples(); ++k) {
    const ScheduleSample& stored = schedule.data().samples[k];
    const TrajectoryPoint point = PaperCircle().Evaluate(stored.s);
    const NominalPoint fresh =
        ComputeNominalPoint(model, point.position, point.acceleration, IkMethod::kSag,
                            StructuralDamping{d.structural_alpha, d.structural_beta}, "test");
    EXPECT_LT((fresh.equilibrium.ee_position() - PaperCircle().Evaluate(stored.s).position).norm(),
              1e-8);
    EXPECT_LT((fresh.equilibrium.L - stored.lengths).norm(), 1e-12);
    ActuatorModel actuator;
    const ClosedLoopFigures f =
        AnalyzeClosedLoop(fresh.linear, actuator, Gains{stored.K_T, stored.K_L});
    EXPECT_NEAR(f.min_ee_damping, stored.min_ee_damping, 1e-9) << k;
    EXPECT_NEAR(f.spectral_abscissa, stored.spectral_abscissa, 1e-9) << k;
  }
}

TEST_F(PaperCaseDesign, GainsFormOneContinuousBranch) {
  // On the symmetric paper case neighbouring samples (36° apart here) must not jump.
  for (const SampleDesign& s : design_->samples) {
    EXPECT_LT(s.change_to_next, 0.25) << "s = " << s.s;
  }
}

TEST_F(PaperCaseDesign, StatesAndRecordsTheAssumedStructuralDamping) {
  const ScheduleDesign& d = *design_;
  EXPECT_TRUE(d.structural_damping_assumed);
  EXPECT_EQ(d.structural_beta, kAssumedStructuralBeta);
  ASSERT_FALSE(d.notes.empty());
  EXPECT_NE(d.notes.front().find("beta = 1e-05 s"), std::string::npos) << d.notes.front();
  const ScheduleProvenance& p = d.schedule.provenance;
  EXPECT_EQ(p.structural_beta, 1e-5);
  EXPECT_EQ(p.structural_alpha, 0.0);
  EXPECT_EQ(p.elements_per_cable, 5);
  EXPECT_EQ(p.goal, "max-damping");
  EXPECT_EQ(p.solver, SolverBackendName(SynthesisOptions().solver));
  EXPECT_NE(p.tool_version.find(ToolVersion()), std::string::npos);
  // The embedded robot is the robot itself (its damping is not rewritten).
  EXPECT_EQ(RobotFingerprint(d.schedule.robot), RobotFingerprint(PaperRobot()));
}

// The typed record says what the schedule was designed for; the provenance's extras no longer
// repeat it (only what the record does not hold, like the figures between samples).
TEST_F(PaperCaseDesign, RecordsWhatItWasDesignedFor) {
  const ScheduleDesign& d = *design_;
  ASSERT_TRUE(d.schedule.design.has_value());
  const ScheduleDesignRecord& record = *d.schedule.design;
  const Trajectory trajectory = ParseTrajectoryJson(record.trajectory_json);
  EXPECT_EQ(trajectory.ToJson(), PaperCircle().ToJson());
  for (const SampleDesign& s : d.samples) {
    EXPECT_EQ(trajectory.Evaluate(s.s).position, PaperCircle().Evaluate(s.s).position) << s.s;
  }
  EXPECT_EQ(record.trajectory_json.find('\n'), std::string::npos) << "compact text";
  EXPECT_EQ(record.ik, "sag");
  EXPECT_EQ(record.goal, "max-damping");
  EXPECT_EQ(record.structure, "full");
  EXPECT_EQ(record.samples, 6);
  const SynthesisOptions defaults;
  EXPECT_EQ(record.damping_target, defaults.damping_target);
  EXPECT_EQ(record.decay_min, defaults.decay_min);
  EXPECT_EQ(record.participation_min, defaults.participation_min);
  EXPECT_EQ(record.gain_bound, defaults.gain_bound);
  EXPECT_EQ(record.structural_damping, "assumed");
  const auto& extras = d.schedule.provenance.extras;
  for (const char* key : {"trajectory_json", "ik", "samples", "structure", "participation_min",
                          "decay_min", "damping_target", "gain_bound", "structural_damping"}) {
    EXPECT_EQ(extras.count(key), 0u) << key;
  }
  EXPECT_EQ(extras.count("between_samples_min_ee_damping"), 1u);
}

TEST(ScheduleSynthesis, RecordFollowsTheOptions) {
  DesignOptions options = SmallDesign(3);
  options.ik = IkMethod::kMassless;
  options.actuator.kind = ActuatorKind::kLength;
  options.structural_beta = 2e-5;
  options.synthesis.structure = GainStructure::kDiagonal;
  options.synthesis.goal = SynthesisGoal::kMaxDecay;
  options.synthesis.damping_target = 0.3;
  options.synthesis.participation_min = 0.25;
  options.synthesis.gain_bound = 4.0;
  options.smoothing_passes = 0;
  options.repair_rounds = 0;
  const Trajectory line = Trajectory::Line({-0.5, 0, 0}, {0.5, 0, 0}, 4.0, "short-line");
  const ScheduleDesign d = DesignSchedule(PaperRobot(), line, options);
  ASSERT_TRUE(d.schedule.design.has_value());
  const ScheduleDesignRecord& record = *d.schedule.design;
  EXPECT_EQ(ParseTrajectoryJson(record.trajectory_json).ToJson(), line.ToJson());
  EXPECT_EQ(record.ik, "massless");
  EXPECT_EQ(record.goal, "max-decay");
  EXPECT_EQ(record.structure, "diagonal");
  EXPECT_EQ(record.samples, 3);
  EXPECT_EQ(record.damping_target, 0.3);
  EXPECT_EQ(record.participation_min, 0.25);
  EXPECT_EQ(record.gain_bound, 4.0);
  EXPECT_EQ(record.structural_damping, "given");
}

TEST(ScheduleSynthesis, LengthActuatorAssumesNoDamping) {
  DesignOptions options = SmallDesign(3);
  options.actuator.kind = ActuatorKind::kLength;
  options.synthesis.goal = SynthesisGoal::kMaxDamping;
  options.smoothing_passes = 0;
  const ScheduleDesign d = DesignSchedule(PaperRobot(), PaperCircle(), options);
  EXPECT_FALSE(d.structural_damping_assumed);
  EXPECT_EQ(d.structural_beta, 0.0);
  EXPECT_EQ(d.schedule.provenance.structural_beta, 0.0);
  ASSERT_TRUE(d.schedule.design.has_value());
  EXPECT_EQ(d.schedule.design->structural_damping, "none");
  for (const SampleDesign& s : d.samples) EXPECT_EQ(s.gains.K_L, Eigen::VectorXd::Zero(4));
}

TEST(ScheduleSynthesis, BitIdenticalForAnyThreadCount) {
  for (SolverBackend solver : {SolverBackend::kNlopt, SolverBackend::kIpopt}) {
    const bool ipopt = solver == SolverBackend::kIpopt;  // slower: fewer samples and iterations
    DesignOptions options = SmallDesign(ipopt ? 3 : 6);
    options.synthesis.solver = solver;
    if (ipopt) options.synthesis.max_iterations = 40;
    auto text = [&](int threads) {
      options.threads = threads;
      return GainScheduleToJson(
          GainSchedule::FromData(DesignSchedule(PaperRobot(), PaperCircle(), options).schedule));
    };
    const std::string one = text(1);
    EXPECT_EQ(one, text(2)) << SolverBackendName(solver);
    EXPECT_EQ(one, text(5)) << SolverBackendName(solver);
  }
}

TEST(ScheduleSynthesis, UnreachableTrajectoryNamesTheTimeAndTheCable) {
  // A line leaving the anchors' box: t = 0 is reachable, the end is not.
  const Trajectory line = Trajectory::Line({0, 0, 0}, {30, 0, 0}, 4.0, "out-of-reach");
  const std::string message =
      ErrorOf([&] { DesignSchedule(PaperRobot(), line, SmallDesign(5)); });
  EXPECT_NE(message.find("trajectory at t = "), std::string::npos) << message;
  EXPECT_NE(message.find("cable"), std::string::npos) << message;
  EXPECT_NE(message.find("unreachable"), std::string::npos) << message;
}

TEST(ScheduleSynthesis, TensionAboveTheLimitAtTheAnchorEndIsAnError) {
  // At the circle's start the EE-end tensions are ≈ 146 N and the anchor ends carry the cables'
  // weight on top (≈ 149 N): a 148 N limit is met by the IK's distribution but not by the cable.
  RobotDescription robot = PaperRobot();
  robot.tension_max = 148.0;
  const std::string message = ErrorOf([&] { DesignSchedule(robot, PaperCircle(), SmallDesign(4)); });
  EXPECT_NE(message.find("trajectory at t = 0 s (sample 0): cable 0 needs an anchor-end tension of"),
            std::string::npos)
      << message;
  EXPECT_NE(message.find("outside the limits [10, 148] N"), std::string::npos) << message;
}

TEST(ScheduleSynthesis, UnmetDampingTargetIsAFailureNamingTheSample) {
  // min-effort must reach ζ_target = 0.7 within a tension-gain bound far too small for it.
  DesignOptions options = SmallDesign(3);
  options.synthesis.goal = SynthesisGoal::kMinEffort;
  options.synthesis.gain_bound = 1e-3;
  options.synthesis.max_iterations = 30;  // infeasible either way; keeps the test short
  const ScheduleDesign d = DesignSchedule(PaperRobot(), PaperCircle(), options);
  EXPECT_FALSE(d.ok());
  // The 3 samples, then every point between them (the target is missed there too).
  ASSERT_EQ(d.failures.size(), 3u + 3u * kPointsBetweenSamples);
  EXPECT_EQ(d.failures[0].rfind("sample 0 (t = 0 s): ", 0), 0u) << d.failures[0];
  EXPECT_EQ(d.failures[3].rfind("between samples 0 and 1 at t = ", 0), 0u) << d.failures[3];
  EXPECT_NE(d.failures[0].find("damping_target 0.7"), std::string::npos) << d.failures[0];
  for (const SampleDesign& s : d.samples) EXPECT_LT(s.figures.min_ee_damping, 0.7);
}

}  // namespace
}  // namespace cdpm
