// The run from rest onto three-cable's circle (start_from_rest.h, start_transient.h). The bare
// circle starts at Rω = 0.63 m/s: the feed-forward pays cable 2 out at ≈ 0.5 m/s while the EE is
// at rest, and the linear start transient takes its tension below zero with the stored
// schedule's first gains and without control. Checked three ways: the matrix exponential of the
// library against a Newmark integration of M Δẍ + C_d Δẋ + K Δx = 0 from Δẋ(0) = −K⁻¹ B L̇
// (docs/synthesis.md, "The min-vibration goal": the start direction), and against the nonlinear
// run without control, whose first slack element is on cable 2. The circle with its 2 s ramp
// (examples/trajectories/three-cable-circle.json) starts at rest: nothing to predict.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include <Eigen/Dense>

#include "cdpm/design/fe_model.h"
#include "cdpm/design/nominal_point.h"
#include "cdpm/design/scheduled_gains.h"
#include "cdpm/design/simulation.h"
#include "cdpm/design/start_from_rest.h"
#include "cdpm/design/start_transient.h"
#include "cdpm/design/trajectory.h"
#include "cdpm/runtime/gain_schedule.h"
#include "cdpm/runtime/robot_description.h"

namespace cdpm {
namespace {

std::string Source(const std::string& relative) { return std::string(CDPM_SOURCE_DIR) + "/" + relative; }

// The example's circle without its ramp (the file before 2026-12-22).
Trajectory BareCircle() {
  return ParseTrajectoryJson(R"({"format": "cdpm-trajectory", "version": 1, "name": "three-cable-circle",
      "type": "circle", "center": [0.5, 0.0, -1.0], "radius": 1.0, "period": 10.0, "phase": 0.0})");
}

TEST(StartFromRest, TheBareCircleSlacksCableTwoWithAndWithoutControl) {
  const RobotDescription robot = LoadRobotFile(Source("examples/robots/three-cable.json"));
  const GainSchedule stored = LoadGainSchedule(Source("schedules/three-cable.json"));
  const ScheduleData& data = stored.data();
  const FeModel model(robot);
  const StructuralDamping damping{data.provenance.structural_alpha, data.provenance.structural_beta};
  const ActuatorModel actuator{data.actuator, data.winch_lag};
  // Its first sample is the circle's start point (the ramp only delays the motion).
  const std::optional<StartFromRest> start =
      PredictStartFromRest(model, BareCircle(), IkMethod::kSag, damping, actuator, GainsOf(data.samples.front()));
  ASSERT_TRUE(start.has_value());
  std::printf("from %.1f / %.1f / %.1f N: with the gains min %.1f / %.1f / %.1f N, without control %.1f / %.1f / "
              "%.1f N; L' = %.3f / %.3f / %.3f m/s\n",
              start->tension_ref[0], start->tension_ref[1], start->tension_ref[2], start->with_gains[0],
              start->with_gains[1], start->with_gains[2], start->without_control[0], start->without_control[1],
              start->without_control[2], start->length_rate[0], start->length_rate[1], start->length_rate[2]);
  EXPECT_NEAR(start->speed, 2.0 * M_PI / 10.0, 1e-12);  // Rω
  EXPECT_EQ(start->worst, 2);
  EXPECT_GT(start->length_rate[2], 0.0);  // paid out
  EXPECT_LT(start->with_gains[2], 0.0);
  EXPECT_LT(start->without_control[2], 0.0);
  EXPECT_NE(StartFromRestWarning(*start, robot.tension_min).find("slacks cable 2"), std::string::npos);

  // Second method, without control: Newmark (average acceleration) on the same linearisation.
  const TrajectoryPoint p0 = BareCircle().Evaluate(0.0);
  const NominalPoint at = ComputeNominalPoint(model, p0.position, p0.acceleration, IkMethod::kSag, damping, "t = 0");
  const LinearModel& lin = at.linear;
  const Eigen::VectorXd x_dot_star = lin.stiffness.partialPivLu().solve(lin.input * start->length_rate);
  const double h = 1e-5;
  const Eigen::MatrixXd M = lin.mass, C = lin.damping, K = lin.stiffness;
  const Eigen::PartialPivLU<Eigen::MatrixXd> lhs(M + 0.5 * h * C + 0.25 * h * h * K);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(lin.num_dofs()), v = -x_dot_star;
  Eigen::VectorXd a = M.partialPivLu().solve(-C * v - K * x);
  Eigen::VectorXd lowest = start->tension_ref;
  for (int k = 0; k < 20000; ++k) {  // 0.2 s, the library's horizon
    const Eigen::VectorXd a_next =
        lhs.solve(-C * (v + 0.5 * h * a) - K * (x + h * v + 0.25 * h * h * a));
    x += h * v + 0.25 * h * h * (a + a_next);
    v += 0.5 * h * (a + a_next);
    a = a_next;
    lowest = lowest.cwiseMin(start->tension_ref + lin.output * x);
  }
  for (int i = 0; i < 3; ++i) {
    // The library samples every 0.5 ms: its minimum is at most the sampling's miss above the true one.
    EXPECT_NEAR(start->without_control[i], lowest[i], 0.02 * start->tension_ref[i]) << "cable " << i;
  }

  // Third: the nonlinear run without control from rest slacks cable 2 first, within 20 ms.
  SimulationOptions options;
  options.duration = 0.1;
  const SimulationResult run = Simulate(model, BareCircle(), SimulationController{}, options);
  int first_cable = -1;
  double first_time = 0.0;
  for (std::size_t k = 0; k < run.series.time.size() && first_cable < 0; ++k) {
    for (int i = 0; i < 3; ++i) {
      if (run.series.tension_min(i, static_cast<Eigen::Index>(k)) <= 0.0) {
        first_cable = i, first_time = run.series.time[k];
        break;
      }
    }
  }
  std::printf("nonlinear run without control: first slack element on cable %d at t = %.3f s\n", first_cable,
              first_time);
  EXPECT_EQ(first_cable, 2);
  EXPECT_LT(first_time, 0.02);
}

TEST(StartFromRest, TheRampedCircleStartsAtRest) {
  const RobotDescription robot = LoadRobotFile(Source("examples/robots/three-cable.json"));
  const GainSchedule stored = LoadGainSchedule(Source("schedules/three-cable.json"));
  const Trajectory ramped = LoadTrajectoryFile(Source("examples/trajectories/three-cable-circle.json"));
  EXPECT_EQ(ramped.Evaluate(0.0).velocity.norm(), 0.0);
  EXPECT_FALSE(PredictStartFromRest(FeModel(robot), ramped, IkMethod::kSag, StructuralDamping{},
                                    ActuatorModel{}, GainsOf(stored.data().samples.front()))
                   .has_value());
}

}  // namespace
}  // namespace cdpm
