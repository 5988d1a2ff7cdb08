// The stored schedules of the example robots beyond the seed (schedules/<robot>.json, `make
// schedules`): each is for the current example robot and trajectory, was designed with the
// targets the rule derives from that robot (design_targets.h), and still passes the closed-loop
// criteria the validation applies (closed_loop_criteria.h) at every sample and at the
// validation's points between samples, recomputed from scratch (fresh inverse kinematics,
// linearisation and AnalyzeClosedLoop). The three-cable schedule is regenerated in full and
// compared bit for bit: the stored files are what the code makes. The nonlinear simulations of
// `cdpm-design validate` are not run here (README "Beyond the seed" gives their figures).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "cdpm/design/closed_loop.h"
#include "cdpm/design/closed_loop_criteria.h"
#include "cdpm/design/design_targets.h"
#include "cdpm/design/fe_model.h"
#include "cdpm/design/modal_analysis.h"
#include "cdpm/design/nominal_point.h"
#include "cdpm/design/schedule_synthesis.h"
#include "cdpm/runtime/gain_schedule.h"
#include "cdpm/runtime/robot_description.h"
#include "cdpm/runtime/schedule_interpolator.h"

namespace cdpm {
namespace {

struct Example {
  const char* robot;       // examples/robots/<robot>.json, schedules/<robot>.json
  const char* trajectory;  // examples/trajectories/<trajectory>.json
  int samples;             // as in the Makefile's `schedules` target (the design record's)
  int stored_samples;      // in the file: those and the ones inserted at the kinks of L(s)
};

// long-span's schedule meets targets capped at the winches' reach, far below the ζ 0.5
// (the slow cable swing is barely damped by EE-end tension feedback): long_span_schedule_test.cc.
const Example kExamples[] = {{"three-cable", "three-cable-circle", 61, 61},
                             {"redundant-eight", "redundant-eight-bounds", 16, 42}};

void PrintTo(const Example& e, std::ostream* os) { *os << e.robot; }

std::string Source(const std::string& relative) { return std::string(CDPM_SOURCE_DIR) + "/" + relative; }

class ExampleSchedule : public ::testing::TestWithParam<Example> {
 protected:
  void SetUp() override {
    const Example& e = GetParam();
    stored_.emplace(LoadGainSchedule(Source(std::string("schedules/") + e.robot + ".json")));
    robot_ = LoadRobotFile(Source(std::string("examples/robots/") + e.robot + ".json"));
    path_.emplace(LoadTrajectoryFile(Source(std::string("examples/trajectories/") + e.trajectory + ".json")));
  }
  const ScheduleData& data() const { return stored_->data(); }
  const ScheduleDesignRecord& record() const { return *data().design; }
  StructuralDamping Damping() const {
    return {data().provenance.structural_alpha, data().provenance.structural_beta};
  }
  ActuatorModel Actuator() const { return ActuatorModel{data().actuator, data().winch_lag}; }
  ClosedLoopTargets Targets() const { return {record().damping_target, record().decay_min}; }
  NominalPoint Fresh(const FeModel& model, double s, const std::string& label) const {
    const TrajectoryPoint p = path_->Evaluate(s);
    return ComputeNominalPoint(model, p.position, p.acceleration, IkMethod::kSag, Damping(), label);
  }

  const GainSchedule& schedule() const { return *stored_; }
  const Trajectory& trajectory() const { return *path_; }

  std::optional<GainSchedule> stored_;
  RobotDescription robot_;
  std::optional<Trajectory> path_;
};

TEST_P(ExampleSchedule, IsForTheCurrentRobotTrajectoryAndDerivedTargets) {
  ASSERT_TRUE(data().design.has_value()) << "regenerate with `make schedules`";
  EXPECT_EQ(schedule().fingerprint(), RobotFingerprint(robot_)) << "the robot changed: `make schedules`";
  EXPECT_EQ(ParseTrajectoryJson(record().trajectory_json).ToJson(), trajectory().ToJson());
  EXPECT_EQ(record().ik, "sag");
  EXPECT_EQ(record().samples, GetParam().samples);
  EXPECT_EQ(schedule().num_samples(), GetParam().stored_samples);
  // The targets are the rule's for this robot along this trajectory, from the open-loop modes.
  const FeModel model(robot_);
  std::vector<Modes> modes;
  std::vector<double> times;
  for (const ScheduleSample& sample : data().samples) {
    times.push_back(sample.s);
    modes.push_back(ComputeModes(Fresh(model, sample.s, "sample").linear));
  }
  const DerivedTargets derived = DeriveTargets(modes, times);
  EXPECT_EQ(record().participation_min, derived.participation_min) << derived.participation_reason;
  EXPECT_EQ(record().decay_min, derived.decay_min) << derived.decay_reason;
}

// The validation's closed-loop scan (cdpm-design validate (b)): every sample and the
// kPointsBetweenSamples points between neighbours, with the runtime's interpolated gains.
TEST_P(ExampleSchedule, MeetsTheClosedLoopCriteriaAtAndBetweenSamples) {
  const FeModel model(robot_);
  const ScheduleData& d = data();
  const int K = schedule().num_samples();
  ScheduleWorkspace workspace(schedule());
  ScheduleEvaluation evaluation(schedule());
  double worst_damping = 1.0;
  double worst_length = 0.0;  // interpolated nominal lengths vs the IK between samples [m]
  for (int k = 0; k < K; ++k) {
    const ScheduleSample& sample = d.samples[k];
    const NominalPoint at = Fresh(model, sample.s, "sample " + std::to_string(k));
    EXPECT_LT((at.equilibrium.L - sample.lengths).cwiseAbs().maxCoeff(), 1e-6) << k;
    const ClosedLoopFigures f =
        AnalyzeClosedLoop(at.linear, Actuator(), Gains{sample.K_T, sample.K_L}, record().participation_min);
    EXPECT_GT(f.num_ee_modes, 0) << k;
    EXPECT_EQ(ClosedLoopShortfall(f, Targets()), "") << "sample " << k;
    EXPECT_NEAR(f.min_ee_damping, sample.min_ee_damping, 1e-6) << k;
    worst_damping = std::min(worst_damping, f.min_ee_damping);
    const double next = k + 1 < K ? d.samples[k + 1].s : (d.periodic ? d.s_max : sample.s);
    for (const double s : PointsBetween(sample.s, next, kPointsBetweenSamples)) {
      Evaluate(schedule(), s, &workspace, &evaluation);
      const NominalPoint between = Fresh(model, s, "between");
      const ClosedLoopFigures g = AnalyzeClosedLoop(between.linear, Actuator(),
                                                    Gains{evaluation.K_T, evaluation.K_L},
                                                    record().participation_min);
      EXPECT_GT(g.num_ee_modes, 0) << "s = " << s;
      EXPECT_EQ(ClosedLoopShortfall(g, Targets()), "") << "s = " << s;
      worst_length = std::max(worst_length, (evaluation.lengths - between.equilibrium.L).cwiseAbs().maxCoeff());
    }
  }
  EXPECT_GE(worst_damping, 0.5) << "the issue's target: min EE damping >= 0.5";
  // validate's nominal.lengths_interpolated limit (1 mm). redundant-eight's trajectory crosses
  // active tension bounds, where L(s) has kinks: the design inserted samples there (16 -> 42).
  EXPECT_LT(worst_length, 1e-3);
}

// The interpolated nominal lengths against the IK at points the design and validate never
// checked (9 per interval, at j/10 of it): the 1 mm holds between their points too.
TEST_P(ExampleSchedule, InterpolatedLengthsHoldBetweenTheCheckedPoints) {
  const FeModel model(robot_);
  const ScheduleData& d = data();
  ScheduleWorkspace workspace(schedule());
  ScheduleEvaluation evaluation(schedule());
  double worst = 0.0, at = 0.0;
  const std::size_t K = d.samples.size();
  for (std::size_t k = 0; k + 1 < K || (d.periodic && k < K); ++k) {
    const double next = k + 1 < K ? d.samples[k + 1].s : d.s_max;  // the periodic wrap
    for (const double s : PointsBetween(d.samples[k].s, next, 9)) {
      const TrajectoryPoint p = path_->Evaluate(s);
      const Equilibrium eq = SolveInverseKinematics(model, p.position, p.acceleration, IkMethod::kSag);
      Evaluate(schedule(), s, &workspace, &evaluation);
      const double e = (evaluation.lengths - eq.L).cwiseAbs().maxCoeff();
      if (e > worst) worst = e, at = s;
    }
  }
  std::printf("%s: interpolated nominal lengths within %.3g mm of the IK at 9 points per interval "
              "(worst at s = %.4g s)\n", GetParam().robot, 1e3 * worst, at);
  EXPECT_LT(worst, 1e-3);
}

INSTANTIATE_TEST_SUITE_P(Robots, ExampleSchedule, ::testing::ValuesIn(kExamples),
                         [](const ::testing::TestParamInfo<Example>& info) {
                           std::string name = info.param.robot;
                           for (char& c : name) c = c == '-' ? '_' : c;
                           return name;
                         });

// The cheapest example (4 elements per cable, 3 cables) designed again with the Makefile's
// options (61 samples: every 0.2 s of the 2 s ramp and the 10 s revolution, so the spline of L(s)
// holds 1 mm at the ramped circle's open end; the command's derived targets): the same gains, lengths and tensions bit for bit (the design does not depend on the
// thread count), so the stored file is what the current code makes.
TEST(ExampleScheduleRegeneration, ThreeCableIsWhatTheCodeMakes) {
  const GainSchedule stored = LoadGainSchedule(Source("schedules/three-cable.json"));
  DesignOptions options;
  options.samples = 61;
  options.threads = 2;
  options.derive_participation_min = options.derive_decay_min = true;  // as the command does
  options.date = stored.data().provenance.date;
  const ScheduleDesign design =
      DesignSchedule(LoadRobotFile(Source("examples/robots/three-cable.json")),
                     LoadTrajectoryFile(Source("examples/trajectories/three-cable-circle.json")), options);
  ASSERT_TRUE(design.ok()) << design.failures.front();
  ASSERT_EQ(design.schedule.samples.size(), stored.data().samples.size());
  for (std::size_t k = 0; k < design.schedule.samples.size(); ++k) {
    const ScheduleSample& a = design.schedule.samples[k];
    const ScheduleSample& b = stored.data().samples[k];
    EXPECT_EQ(a.s, b.s) << k;
    EXPECT_TRUE(a.lengths == b.lengths) << k;
    EXPECT_TRUE(a.tensions_ref == b.tensions_ref) << k;
    EXPECT_TRUE(a.K_T == b.K_T) << k << "\nregenerated\n" << a.K_T << "\nstored\n" << b.K_T;
    EXPECT_TRUE(a.K_L == b.K_L) << k;
  }
  EXPECT_EQ(design.schedule.design->participation_min, stored.data().design->participation_min);
  EXPECT_EQ(design.schedule.design->decay_min, stored.data().design->decay_min);
}

}  // namespace
}  // namespace cdpm
