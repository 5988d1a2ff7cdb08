// Targets capped at the winches' reach (DesignOptions::reach_margin, reachable_targets.cc): on
// long-span the derived decay floor (0.1166 1/s) is out of reach of the 0.19 Hz cable swing, so
// the design lowers it to half of what tension feedback reached, records why, and the samples
// then meet the capped targets. The reach is checked against a second method: the decentralised
// scan (one gain g·I, brute force over g) at the recorded sample cannot beat the synthesis' reach.
#include <gtest/gtest.h>

#include <string>

#include "cdpm/design/closed_loop.h"
#include "cdpm/design/fe_model.h"
#include "cdpm/design/gain_synthesis.h"
#include "cdpm/design/nominal_point.h"
#include "cdpm/design/schedule_synthesis.h"
#include "cdpm/design/trajectory.h"
#include "cdpm/runtime/robot_description.h"

namespace cdpm {
namespace {

std::string Source(const std::string& relative) { return std::string(CDPM_SOURCE_DIR) + "/" + relative; }

TEST(ReachableTargets, LongSpanDecayFloorIsCappedAtWhatTheWinchesReach) {
  const RobotDescription robot = LoadRobotFile(Source("examples/robots/long-span.json"));
  const Trajectory path = LoadTrajectoryFile(Source("examples/trajectories/long-span-line.json"));
  DesignOptions options;
  options.samples = 3;  // t = 0, 20, 40 s: the swing mode is an EE mode at the last two
  options.threads = 2;
  options.derive_participation_min = options.derive_decay_min = true;
  options.reach_margin = kReachMargin;
  options.synthesis.goal = SynthesisGoal::kMaxDamping;
  options.date = "2026-12-22T00:00:00Z";
  const ScheduleDesign design = DesignSchedule(robot, path, options);
  ASSERT_TRUE(design.schedule.design.has_value());
  const ScheduleDesignRecord& record = *design.schedule.design;
  ASSERT_FALSE(record.reach_caps.empty()) << "the derived floor was not capped";
  const ScheduleTargetCap* decay = nullptr;
  for (const ScheduleTargetCap& cap : record.reach_caps) {
    if (cap.target == "decay_min") decay = &cap;
  }
  ASSERT_NE(decay, nullptr);
  EXPECT_NEAR(decay->requested, 0.1166, 1e-3);  // the derived floor (docs/synthesis.md)
  EXPECT_EQ(record.decay_min, decay->margin * decay->reached);
  EXPECT_LT(decay->reached, decay->requested);
  EXPECT_GT(decay->reached, 0.0);
  EXPECT_GE(decay->samples_missed, 1);
  EXPECT_LT(decay->mode_frequency_hz, 0.25);  // the cable swing (0.14–0.19 Hz open loop)
  EXPECT_GE(decay->mode_participation, record.participation_min);
  bool noted = false;
  for (const std::string& note : design.notes) noted |= note.find("decay_min capped") != std::string::npos;
  EXPECT_TRUE(noted);

  // Every sample meets the capped targets, recomputed from scratch.
  const FeModel model(robot);
  const StructuralDamping damping{design.schedule.provenance.structural_alpha,
                                  design.schedule.provenance.structural_beta};
  const ActuatorModel actuator{design.schedule.actuator, design.schedule.winch_lag};
  for (const ScheduleSample& sample : design.schedule.samples) {
    const TrajectoryPoint p = path.Evaluate(sample.s);
    const NominalPoint at =
        ComputeNominalPoint(model, p.position, p.acceleration, IkMethod::kSag, damping, "sample");
    const ClosedLoopFigures f =
        AnalyzeClosedLoop(at.linear, actuator, Gains{sample.K_T, sample.K_L}, record.participation_min);
    EXPECT_TRUE(f.stable) << sample.s;
    EXPECT_GE(f.min_ee_decay, record.decay_min * (1.0 - 1e-6)) << sample.s;
    EXPECT_GE(f.min_ee_damping, record.damping_target * (1.0 - 1e-6)) << sample.s;
  }

  // Second method at the sample that set the cap: the best single decentralised gain for decay.
  const TrajectoryPoint p = path.Evaluate(decay->s);
  const NominalPoint at = ComputeNominalPoint(model, p.position, p.acceleration, IkMethod::kSag, damping, "cap");
  SynthesisOptions scan = options.synthesis;
  scan.goal = SynthesisGoal::kMaxDecay;
  scan.damping_target = 1e-9;
  scan.participation_min = record.participation_min;
  const SynthesisResult g = ScanDecentralizedGain(at.linear, actuator, scan, scan.leak_min);
  ASSERT_TRUE(g.figures.stable) << g.message;
  EXPECT_LE(g.figures.min_ee_decay, decay->reached * (1.0 + 1e-6)) << g.message;
  // ... and the request is far above both: the cap was needed.
  EXPECT_LT(g.figures.min_ee_decay, 0.1 * decay->requested);
}

}  // namespace
}  // namespace cdpm
