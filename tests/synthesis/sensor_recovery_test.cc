// What each sensor set recovers of the full-state LQR's improvement (docs/synthesis.md, "Sensor
// sets"), on the paper case (n = 5, β = 1e-5 s as the stored design assumes) at the circle's start
// (EE at (1, 0, 0) m, its centripetal acceleration) and at its centre with the EE held:
//   RMS_a = sqrt(1/T ∫₀ᵀ Δx_EE,a(t)² dt), T = 10 s, after a unit force impulse (1 N·s) on the EE
//   along axis a (Δẋ(0) = M⁻¹ e_a), for no control (winches held), the output-feedback design of
//   the set, and the vibration LQR reference (lqr_reference.h, its default weights);
//   recovered_a = (RMS_open − RMS_design) / (RMS_open − RMS_lqr).
// The integral is exact on the samples of x(t) = e^{At} x₀ (e^{A h}, h = 0.5 ms, trapezoid: the
// 10 Hz EE modes are integrated to ~1e-4). The table is printed (the figures of the docs); the
// assertions are the properties that must hold whatever the figures: every converged design
// stable, the LQR better than no control, the gains of the set asked for. A richer set starts
// from the EE-tension design with its new blocks at 0 (its reduced model differs, so it is not
// that design's optimum: the damping can end lower, measured at the start with anchor-tension).
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <gtest/gtest.h>
#include <unsupported/Eigen/MatrixFunctions>

#include "cdpm/design/closed_loop.h"
#include "cdpm/design/fe_model.h"
#include "cdpm/design/gain_synthesis.h"
#include "cdpm/design/inverse_kinematics.h"
#include "cdpm/design/linearization.h"
#include "cdpm/design/lqr_reference.h"
#include "cdpm/design/trajectory.h"
#include "cdpm/runtime/robot_description.h"

namespace cdpm {
namespace {

constexpr double kHorizon = 10.0;  // [s]
constexpr double kStep = 5e-4;     // [s]

// RMS over [0, kHorizon] of Δx_EE along the impulse's axis, for each axis, under ṡ = A s.
Eigen::Vector3d ImpulseRms(const Eigen::MatrixXd& a, const Eigen::MatrixXd& impulse_states, int ee_dof) {
  const Eigen::MatrixXd phi = (a * kStep).exp();
  const int steps = static_cast<int>(std::lround(kHorizon / kStep));
  Eigen::Vector3d rms;
  for (int axis = 0; axis < 3; ++axis) {
    Eigen::VectorXd s = impulse_states.col(axis);
    double integral = 0.0, previous = std::pow(s(ee_dof + axis), 2);
    for (int k = 0; k < steps; ++k) {
      s = phi * s;
      const double now = std::pow(s(ee_dof + axis), 2);
      integral += 0.5 * kStep * (previous + now);
      previous = now;
    }
    rms(axis) = std::sqrt(integral / kHorizon);
  }
  return rms;
}

struct Case {
  const char* name;
  bool hold;  // the circle's centre, EE held; else the circle's start
  SynthesisGoal goal;
};
void PrintTo(const Case& c, std::ostream* out) { *out << c.name; }

class SensorRecovery : public ::testing::TestWithParam<Case> {};

TEST_P(SensorRecovery, EverySet) {
  const Case& c = GetParam();
  RobotDescription robot = PaperRobot();
  robot.elements_per_cable = 5;
  robot.rayleigh_beta = 1e-5;
  const FeModel fe(robot);
  const Trajectory circle = PaperCircle();
  TrajectoryPoint point = circle.Evaluate(0.0);
  if (c.hold) {  // the circle's centre: the mean of the EE positions over one period
    point = TrajectoryPoint{};
    for (int k = 0; k < 8; ++k) point.position += circle.Evaluate(circle.duration() * k / 8.0).position / 8.0;
  }
  const std::vector<SensorSet> sets = {SensorSet{}, SensorSet{true, true, false},
                                       SensorSet{true, false, true}, SensorSet{true, true, true}};
  const ActuatorModel actuator;  // rate, τ = 0: the stored design's
  const Equilibrium eq = SolveInverseKinematics(fe, point.position, point.acceleration, IkMethod::kSag);
  const LinearModel model = Linearize(fe, eq);
  const int n = model.num_dofs(), N = model.num_cables();
  const VibrationLqrReference lqr = ComputeVibrationLqr(model, actuator);
  ASSERT_EQ(lqr.lqr.status, LqrStatus::kSolved);
  Eigen::MatrixXd a_open, b_open;
  OpenLoopPlant(model, actuator, &a_open, &b_open);
  const Eigen::Vector3d rms_open = ImpulseRms(a_open, lqr.impulse_states, model.ee_dof);
  const Eigen::Vector3d rms_lqr = ImpulseRms(a_open - b_open * lqr.lqr.K, lqr.impulse_states, model.ee_dof);
  for (int axis = 0; axis < 3; ++axis) EXPECT_LT(rms_lqr(axis), rms_open(axis)) << axis;
  char line[256];
  std::string table;
  std::snprintf(line, sizeof line, "%s: impulse RMS x/y/z open loop %.4g %.4g %.4g mm, LQR %.4g %.4g %.4g mm\n",
                c.name, 1e3 * rms_open(0), 1e3 * rms_open(1), 1e3 * rms_open(2), 1e3 * rms_lqr(0),
                1e3 * rms_lqr(1), 1e3 * rms_lqr(2));
  table += line;
  SynthesisOptions options;
  options.goal = c.goal;
  if (c.goal == SynthesisGoal::kMinVibration) {
    options.damping_target = kMinVibrationDampingFloor;
    options.decay_min = kMinVibrationDecayFloor;
    options.vibration.start = 0.0;  // the impulses only: the measure of this table
  }
  Gains tension_only;  // the richer sets start from it, their new blocks at 0
  for (const SensorSet& sensors : sets) {
    options.sensors = sensors;
    const bool richer = sensors != SensorSet{};
    const SynthesisResult result = SynthesizeGains(model, actuator, options, richer ? &tension_only : nullptr);
    // A converged design meets its constraints on the full model (strictly stable); any other
    // outcome is reported in the table (docs/synthesis.md, "Sensor sets": a known defect).
    if (result.status == SynthesisStatus::kConverged) {
      EXPECT_TRUE(result.figures.stable) << sensors.ListName() << ": " << result.message;
    }
    EXPECT_EQ(result.gains.sensors(), sensors);
    if (!richer) {
      ASSERT_TRUE(result.figures.stable) << result.message;
      tension_only = result.gains;
    }
    const Eigen::MatrixXd a_cl = ClosedLoopMatrix(model, actuator, result.gains);
    ASSERT_EQ(a_cl.rows(), 2 * n + N);
    const Eigen::Vector3d rms = ImpulseRms(a_cl, lqr.impulse_states, model.ee_dof);
    const Eigen::Vector3d recovered = 100.0 * (rms_open - rms).cwiseQuotient(rms_open - rms_lqr);
    std::snprintf(line, sizeof line, "  %-37s min EE zeta %6.3f  RMS %.4g %.4g %.4g mm  recovered %5.1f %5.1f %5.1f %%  (%s)\n",
                  sensors.ListName().c_str(), result.figures.min_ee_damping, 1e3 * rms(0), 1e3 * rms(1),
                  1e3 * rms(2), recovered(0), recovered(1), recovered(2), ToString(result.status));
    table += line;
  }
  std::printf("%s", table.c_str());
}

INSTANTIATE_TEST_SUITE_P(
    PaperCase, SensorRecovery,
    ::testing::Values(Case{"StartMaxDamping", false, SynthesisGoal::kMaxDamping},
                      Case{"CentreMaxDamping", true, SynthesisGoal::kMaxDamping},
                      Case{"StartMinVibration", false, SynthesisGoal::kMinVibration},
                      Case{"CentreMinVibration", true, SynthesisGoal::kMinVibration}),
    [](const ::testing::TestParamInfo<Case>& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace cdpm
