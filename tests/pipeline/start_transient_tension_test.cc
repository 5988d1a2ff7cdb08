// The start at rest of the paper circle on the linear model (docs/synthesis.md, "Slack at the
// start"): the EE at rest while the nominal lengths start at full speed is the state error
// Δẋ = −ẋ* (vibration_energy.h, the start direction). Its EE-end tensions T_ref + ΔT(t), on the
// exact discretisation e^{A h} of the closed loop over the first 200 ms (start_transient.h), tell whether the trailing
// cables (3 and 4, which the feed-forward pays out) go slack. The min-vibration design at the
// circle's start without the start's tension weight lets them fall below zero (the stored schedule's
// 19 slack events of the nonlinear run); with the command's w_T = 6e-4 m/N they keep >= 10 % of
// their reference, at a cost in J that the test states.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "cdpm/design/closed_loop.h"
#include "cdpm/design/fe_model.h"
#include "cdpm/design/gain_synthesis.h"
#include "cdpm/design/nominal_point.h"
#include "cdpm/design/start_transient.h"
#include "cdpm/design/trajectory.h"
#include "cdpm/design/vibration_energy.h"
#include "cdpm/runtime/robot_description.h"

namespace cdpm {
namespace {

// min over t ∈ [0, 0.2 s] of T_ref,i + ΔT_i(t), per cable, from Δx = 0, Δẋ = −ẋ*, ΔL = 0.
Eigen::VectorXd StartTensionMin(const LinearModel& model, const ActuatorModel& actuator, const Gains& gains,
                                const Eigen::VectorXd& length_rate, const Eigen::VectorXd& tension_ref) {
  return PredictStartTransientTensions(model, actuator, gains, length_rate, tension_ref).min_tension;
}

TEST(StartTransientTension, TheTensionWeightKeepsTheTrailingCablesTaut) {
  const FeModel fe(PaperRobot());
  const Trajectory circle = PaperCircle();
  const StructuralDamping damping{0.0, 1e-5};  // the stored schedule's assumption
  const double dt = 1e-3;
  const TrajectoryPoint p0 = circle.Evaluate(0.0), p1 = circle.Evaluate(dt);
  const NominalPoint a = ComputeNominalPoint(fe, p0.position, p0.acceleration, IkMethod::kSag, damping, "t = 0");
  const NominalPoint b = ComputeNominalPoint(fe, p1.position, p1.acceleration, IkMethod::kSag, damping, "t = dt");
  const Eigen::VectorXd length_rate = (b.equilibrium.L - a.equilibrium.L) / dt;
  const Eigen::VectorXd tension_ref = a.equilibrium.tension_ee_end;
  const ActuatorModel actuator;  // rate, τ = 0

  SynthesisOptions options;
  options.goal = SynthesisGoal::kMinVibration;
  options.damping_target = kMinVibrationDampingFloor;
  options.nominal_length_rate = length_rate;
  const SynthesisResult plain = SynthesizeGains(a.linear, actuator, options);
  options.vibration.tension = 6e-4;
  const SynthesisResult weighted = SynthesizeGains(a.linear, actuator, options);
  ASSERT_EQ(plain.status, SynthesisStatus::kConverged) << plain.message;
  ASSERT_EQ(weighted.status, SynthesisStatus::kConverged) << weighted.message;

  const Eigen::VectorXd low_plain = StartTensionMin(a.linear, actuator, plain.gains, length_rate, tension_ref);
  const Eigen::VectorXd low_weighted = StartTensionMin(a.linear, actuator, weighted.gains, length_rate, tension_ref);
  VibrationWeights ee_only = options.vibration;
  ee_only.tension = 0.0;
  const double j_plain = VibrationEnergy(a.linear, actuator, plain.gains, ee_only, length_rate);
  const double j_weighted = VibrationEnergy(a.linear, actuator, weighted.gains, ee_only, length_rate);
  std::printf("min tension of the start [N], cables 1-4: w_T = 0: %.1f %.1f %.1f %.1f (zeta %.3f, J %.4g); "
              "w_T = 6e-4: %.1f %.1f %.1f %.1f (zeta %.3f, J without the tension rows %.4g)\n",
              low_plain[0], low_plain[1], low_plain[2], low_plain[3], plain.figures.min_ee_damping, j_plain,
              low_weighted[0], low_weighted[1], low_weighted[2], low_weighted[3],
              weighted.figures.min_ee_damping, j_weighted);
  // Without the weight the trailing cables go slack (the linear model crosses zero) ...
  EXPECT_LT(std::min(low_plain[2], low_plain[3]), 0.0);
  // ... with it every cable keeps >= 10 % of its reference tension ...
  for (int i = 0; i < 4; ++i) EXPECT_GT(low_weighted[i], 0.1 * tension_ref[i]) << "cable " << i + 1;
  // ... for more EE energy (the price: the EE modes' damping rises off the floor).
  EXPECT_GT(j_weighted, j_plain);
}

}  // namespace
}  // namespace cdpm
