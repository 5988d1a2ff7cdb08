// schedules/long-span.json (Makefile `schedules`): designed again with the Makefile's options it is
// the same bit for bit, and its gains meet the record's (capped) targets at every sample and at
// validate's points between samples, recomputed from scratch. The caps are the reach rule's
// (reachable_targets.cc): the record's targets are margin × the recorded reach. The issue's
// ζ >= 0.5 is not met: the cable swing's reach is ~5e-4 (README "Beyond the seed").
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>

#include "cdpm/design/closed_loop.h"
#include "cdpm/design/closed_loop_criteria.h"
#include "cdpm/design/fe_model.h"
#include "cdpm/design/nominal_point.h"
#include "cdpm/design/schedule_synthesis.h"
#include "cdpm/design/trajectory.h"
#include "cdpm/runtime/gain_schedule.h"
#include "cdpm/runtime/robot_description.h"
#include "cdpm/runtime/schedule_interpolator.h"
#include "support/capped_schedule.h"

namespace cdpm {
namespace {

std::string Source(const std::string& relative) { return std::string(CDPM_SOURCE_DIR) + "/" + relative; }

// As the Makefile's line.
// 24 samples: 12 miss validate's 1 mm on the interpolated lengths (8.5 mm).
DesignOptions MakefileOptions(const std::string& date) { return cdpm::testing::CappedDiagonalOptions(24, 0.25, date); }

TEST(LongSpanSchedule, IsWhatTheCodeMakesAndMeetsItsCappedTargets) {
  const GainSchedule stored = LoadGainSchedule(Source("schedules/long-span.json"));
  const ScheduleData& d = stored.data();
  ASSERT_TRUE(d.design.has_value());
  const ScheduleDesignRecord& record = *d.design;
  const RobotDescription robot = LoadRobotFile(Source("examples/robots/long-span.json"));
  const Trajectory path = LoadTrajectoryFile(Source("examples/trajectories/long-span-line.json"));
  EXPECT_EQ(stored.fingerprint(), RobotFingerprint(robot)) << "the robot changed: `make schedules`";

  const ScheduleDesign design = DesignSchedule(robot, path, MakefileOptions(d.provenance.date));
  ASSERT_TRUE(design.ok()) << design.failures.front();
  ASSERT_EQ(design.schedule.samples.size(), d.samples.size());
  for (std::size_t k = 0; k < d.samples.size(); ++k) {
    const ScheduleSample& a = design.schedule.samples[k];
    const ScheduleSample& b = d.samples[k];
    EXPECT_EQ(a.s, b.s) << k;
    EXPECT_TRUE(a.lengths == b.lengths) << k;
    EXPECT_TRUE(a.K_T == b.K_T) << k << "\nregenerated\n" << a.K_T << "\nstored\n" << b.K_T;
    EXPECT_TRUE(a.K_L == b.K_L) << k;
  }
  EXPECT_EQ(design.schedule.design->decay_min, record.decay_min);
  EXPECT_EQ(design.schedule.design->damping_target, record.damping_target);

  // The record's targets are the caps: margin × reach, below the requests.
  cdpm::testing::ExpectTargetsAreTheReachCaps(record);

  // validate's closed-loop scan, from scratch: every sample and the points between samples.
  const FeModel model(robot);
  const StructuralDamping damping{d.provenance.structural_alpha, d.provenance.structural_beta};
  const ActuatorModel actuator{d.actuator, d.winch_lag};
  const ClosedLoopTargets targets{record.damping_target, record.decay_min};
  ScheduleWorkspace workspace(stored);
  ScheduleEvaluation evaluation(stored);
  auto figures_at = [&](double s, const Gains& gains) {
    const TrajectoryPoint p = path.Evaluate(s);
    const NominalPoint at = ComputeNominalPoint(model, p.position, p.acceleration, IkMethod::kSag, damping, "s");
    return AnalyzeClosedLoop(at.linear, actuator, gains, record.participation_min);
  };
  double at_samples = 1.0, between = 1.0;
  const int K = static_cast<int>(d.samples.size());
  for (int k = 0; k < K; ++k) {
    const ClosedLoopFigures f = figures_at(d.samples[k].s, Gains{d.samples[k].K_T, d.samples[k].K_L});
    EXPECT_GT(f.num_ee_modes, 0) << k;
    EXPECT_EQ(ClosedLoopShortfall(f, targets), "") << "sample " << k;
    at_samples = std::min(at_samples, f.min_ee_damping);
    if (k + 1 == K) break;
    for (const double s : PointsBetween(d.samples[k].s, d.samples[k + 1].s, kPointsBetweenSamples)) {
      Evaluate(stored, s, &workspace, &evaluation);
      const ClosedLoopFigures g = figures_at(s, Gains{evaluation.K_T, evaluation.K_L});
      EXPECT_GT(g.num_ee_modes, 0) << "s = " << s;
      EXPECT_EQ(ClosedLoopShortfall(g, targets), "") << "s = " << s;
      between = std::min(between, g.min_ee_damping);
    }
  }
  std::printf("long-span: min EE damping %.4g at the samples, %.4g between them (targets %.4g, "
              "decay %.4g 1/s)\n", at_samples, between, record.damping_target, record.decay_min);
}

}  // namespace
}  // namespace cdpm
