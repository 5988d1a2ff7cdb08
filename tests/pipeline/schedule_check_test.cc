// The design's check between samples (schedule_check.cc, a private phase): it must look at the
// points the validation scans, not only at the midpoint of each interval.
#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "cdpm/design/closed_loop.h"
#include "cdpm/design/closed_loop_criteria.h"
#include "cdpm/design/nominal_point.h"
#include "cdpm/runtime/gain_schedule.h"
#include "cdpm/runtime/schedule_interpolator.h"
#include "design_phases.h"

namespace cdpm {
namespace {

// Zero tension gains and the leak gains below, spline-interpolated: on its own each cable's length
// loop has the eigenvalue −K_L,i(t) (docs/model.md §5, rate actuator), so the closed loop is
// unstable wherever the interpolated leak dips below 0. The periodic spline through
// K_L = 0.05, 1, 0.05, 4 (t = 0, 2.5, 5, 7.5 s) dips to about −0.14 at t = 0.5 s, the first of
// the validation's points between samples 0 and 1, and is positive at their midpoint 1.25 s.
constexpr double kLeaks[4] = {0.05, 1.0, 0.05, 4.0};
constexpr double kDipTime = 0.5, kMidTime = 1.25;  // [s]

TEST(ScheduleCheck, CatchesAnInstabilityBetweenSamplesThatTheMidpointMisses) {
  DesignOptions options;
  options.samples = 4;
  options.threads = 1;
  options.interpolation = Interpolation::kSpline;
  const DesignProgressCallback progress;
  const Trajectory circle = PaperCircle();  // DesignState keeps a reference
  detail::DesignState state(PaperRobot(), circle, options, progress);
  detail::ChooseStructuralDamping(&state);
  detail::ComputeNominals(&state);
  const int N = state.model.num_cables();
  state.results.assign(options.samples, SynthesisResult());
  for (int k = 0; k < options.samples; ++k) {
    state.results[k].status = SynthesisStatus::kConverged;
    state.results[k].gains = Gains{Eigen::MatrixXd::Zero(N, N), Eigen::VectorXd::Constant(N, kLeaks[k])};
    state.results[k].figures = AnalyzeClosedLoop(state.Linear(k), options.actuator, state.results[k].gains,
                                                 options.synthesis.participation_min);  // as Finish does
  }
  detail::FillSchedule(&state);
  const GainSchedule schedule = GainSchedule::FromData(state.design.schedule);

  // The construction: the interpolated leak dips below 0 at the dip, not at the midpoint, where
  // the closed loop is strictly stable.
  ScheduleWorkspace workspace(schedule);
  ScheduleEvaluation evaluation(schedule);
  Evaluate(schedule, kDipTime, &workspace, &evaluation);
  ASSERT_LT(evaluation.K_L.minCoeff(), -0.05);
  Evaluate(schedule, kMidTime, &workspace, &evaluation);
  ASSERT_GT(evaluation.K_L.minCoeff(), 0.05);
  const TrajectoryPoint mid = circle.Evaluate(kMidTime);
  const NominalPoint mid_nominal = ComputeNominalPoint(
      state.model.point_mass(), mid.position, mid.acceleration, options.ik,
      StructuralDamping{state.design.structural_alpha, state.design.structural_beta}, "midpoint");
  ASSERT_TRUE(AnalyzeClosedLoop(mid_nominal.linear, options.actuator,
                                Gains{evaluation.K_T, evaluation.K_L}, options.synthesis.participation_min)
                  .stable);

  // The check: at the validation's points, the dip among them; the interval fails, and so does
  // the design, naming the point.
  detail::Check(&state);
  detail::Judge(&state);
  const std::vector<double> between = PointsBetween(0.0, 2.5, kPointsBetweenSamples);
  ASSERT_EQ(state.design.midpoints.size(), 4u * between.size());
  for (std::size_t j = 0; j < between.size(); ++j) {
    EXPECT_EQ(state.design.midpoints[j].s, between[j]);
    EXPECT_EQ(state.design.midpoints[j].interval, 0);
  }
  EXPECT_EQ(state.design.midpoints[0].s, kDipTime);
  EXPECT_FALSE(state.design.midpoints[0].figures.stable);
  EXPECT_FALSE(detail::IntervalPasses(state, schedule, 0));
  EXPECT_FALSE(state.design.ok());
  bool named = false;
  for (const std::string& f : state.design.failures) {
    named = named || f.find("between samples 0 and 1 at t = 0.5 s: with the interpolated gains, "
                            "not strictly stable") != std::string::npos;
  }
  EXPECT_TRUE(named);
}

TEST(ClosedLoopCriteria, PointsAndThresholdsAreTheValidations) {
  EXPECT_EQ(PointsBetween(0.0, 2.5, 4), (std::vector<double>{0.5, 1.0, 1.5, 2.0}));
  EXPECT_TRUE(PointsBetween(1.0, 1.0, 4).empty());
  const ClosedLoopTargets targets{0.7, 0.5};
  EXPECT_FALSE(MeetsStability(0.0));
  EXPECT_TRUE(MeetsStability(-1e-12));
  // Targets hold within kTargetRelativeTolerance (an optimiser's active constraint), not beyond.
  EXPECT_TRUE(MeetsDamping(0.7, targets));
  EXPECT_TRUE(MeetsDamping(0.7 * (1 - 0.5 * kTargetRelativeTolerance), targets));
  EXPECT_FALSE(MeetsDamping(0.7 * (1 - 2 * kTargetRelativeTolerance), targets));
  EXPECT_TRUE(MeetsDecay(0.5, targets));
  EXPECT_TRUE(MeetsDecay(0.5 * (1 - 0.5 * kTargetRelativeTolerance), targets));
  EXPECT_FALSE(MeetsDecay(0.5 * (1 - 2 * kTargetRelativeTolerance), targets));
  EXPECT_FALSE(MeetsDecay(0.0, ClosedLoopTargets{0.7, 0.0}));  // σ > 0 without a floor
  ClosedLoopFigures f;
  f.spectral_abscissa = -1.0;
  f.min_ee_damping = 0.65;
  f.min_ee_decay = 1.0;
  EXPECT_EQ(ClosedLoopShortfall(f, targets), "min EE damping 0.65 < 0.7");
  f.min_ee_damping = 0.8;
  EXPECT_EQ(ClosedLoopShortfall(f, targets), "");
}

}  // namespace
}  // namespace cdpm
