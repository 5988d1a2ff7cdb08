// A rigid platform's ee-velocity sensor and min-vibration measure (docs/synthesis.md, "Rigid
// platforms"): the velocity rows of the output map are the platform's twist [v_G; ω], checked
// by central differences of the nonlinear pose along q* ⊕ tδ (ω from Ṙ Rᵀ = [ω]×); the stacked
// gains take N × 6 velocity columns and refuse N × 3 in one line; the min-vibration measure has
// the rotation rows w_θ Δθ and the moment impulses, and its adjoint gradient in every gain column
// (the angular ones included) matches central differences.
#include <cmath>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "cdpm/design/closed_loop.h"
#include "cdpm/design/platform_linearization.h"
#include "cdpm/design/platform_sag_ik.h"
#include "cdpm/design/vibration_energy.h"
#include "cdpm/runtime/input_error.h"
#include "energy_evaluator.h"
#include "first_order_plant.h"
#include "model/platform_test_util.h"
#include "support/finite_difference.h"
#include "support/matrix_compare.h"

namespace cdpm::detail {
namespace {

const SensorSet kVelocity{true, false, true};

struct Fixture {
  PlatformModel model;
  PlatformEquilibrium eq;
  LinearModel linear;
};

// β = 1e-4 s as the point-mass energy tests: undamped cable modes make J ill-conditioned.
Fixture MakeFixture(int layout) {
  RobotDescription robot = testing::PlatformLayout(layout);
  robot.rayleigh_beta = 1e-4;
  PlatformModel model(robot);
  const Eigen::Vector3d p(0.8, -0.5, layout == 2 ? 0.2 : -1.0);
  const PlatformIkResult ik =
      SolvePlatformSagIk(model, p, RotationFromVector(model.platform().orientation));
  LinearModel linear = LinearizePlatform(model, ik.equilibrium);
  return {std::move(model), ik.equilibrium, std::move(linear)};
}

Eigen::Vector3d Vee(const Eigen::Matrix3d& w) { return {w(2, 1), w(0, 2), w(1, 0)}; }

class PlatformTwist : public ::testing::TestWithParam<int> {};

// y_v = C_v Δẋ against d/dt of the nonlinear pose of q(t) = q* ⊕ t δ at t = 0.
TEST_P(PlatformTwist, VelocityRowsAreTheTwistOfTheNonlinearPose) {
  const Fixture f = MakeFixture(GetParam());
  ASSERT_EQ(f.linear.ee_num_dofs, 6);
  const MeasuredRows rows = MeasuredRowsOf(f.linear, kVelocity);
  const int N = f.model.num_cables(), ndof = f.model.num_dofs();
  ASSERT_EQ(rows.velocity.rows(), N + 6);
  EXPECT_EQ(rows.position.bottomRows(6).cwiseAbs().maxCoeff(), 0.0);  // a rate, not a position
  EXPECT_EQ(rows.length.bottomRows(6).cwiseAbs().maxCoeff(), 0.0);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 3; ++trial) {
    Eigen::VectorXd delta(ndof);
    for (int i = 0; i < ndof; ++i) delta(i) = u(rng);
    const double h = 1e-5;
    const PlatformState plus = f.model.Retract(f.eq.state, h * delta);
    const PlatformState minus = f.model.Retract(f.eq.state, -h * delta);
    Eigen::VectorXd twist(6);
    twist.head(3) = (plus.position - minus.position) / (2 * h);
    twist.tail(3) = Vee((plus.rotation - minus.rotation) / (2 * h) * f.eq.state.rotation.transpose());
    const Eigen::VectorXd linear = rows.velocity.bottomRows(6) * delta;
    EXPECT_LT((linear - twist).cwiseAbs().maxCoeff(), 1e-8 * twist.norm()) << trial;
    EXPECT_GT(twist.tail(3).norm(), 0.1);  // the angular part is exercised
  }
}

INSTANTIATE_TEST_SUITE_P(ThreeIrregularLayouts, PlatformTwist, ::testing::Values(0, 1, 2));

Gains PlatformGains(const LinearModel& model, int velocity_columns, unsigned seed) {
  const int N = model.num_cables();
  const double d_ref = model.feedthrough.cwiseAbs().mean();
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> noise(-1.0, 1.0);
  Gains g;
  g.K_T = (-20.0 / d_ref) * Eigen::MatrixXd::Identity(N, N);
  for (int i = 0; i < N; ++i) {
    for (int j = 0; j < N; ++j) g.K_T(i, j) += (2.0 / d_ref) * noise(random);
  }
  g.K_L = Eigen::VectorXd::Constant(N, 2.0);
  g.K_V.resize(N, velocity_columns);
  for (int i = 0; i < N; ++i) {
    for (int a = 0; a < velocity_columns; ++a) g.K_V(i, a) = 0.02 * noise(random);
  }
  return g;
}

TEST(PlatformSensors, TheClosedLoopTakesSixVelocityColumnsAndRefusesThree) {
  const Fixture f = MakeFixture(0);
  const ActuatorModel rate{ActuatorKind::kRate, 0.0};
  const Gains six = PlatformGains(f.linear, 6, 3u);
  const Eigen::MatrixXd a = ClosedLoopMatrix(f.linear, rate, six);
  // The hand-assembled command rows: ΔL̇ = −K_T (C Δx + D ΔL) − K_V [Δṗ; Δθ̇] − K_L ΔL.
  const int n = f.linear.num_dofs(), N = f.linear.num_cables(), e = f.linear.ee_dof;
  Eigen::MatrixXd expected = Eigen::MatrixXd::Zero(N, 2 * n + N);
  expected.leftCols(n) = -six.K_T * f.linear.output;
  expected.middleCols(n + e, 6) = -six.K_V;
  expected.rightCols(N) = -six.K_T * Eigen::MatrixXd(f.linear.feedthrough.asDiagonal());
  expected.rightCols(N).diagonal() -= six.K_L;
  EXPECT_TRUE(testing::MatricesNear(a.bottomRows(N), expected, 1e-12));
  std::string message;
  try {
    ClosedLoopMatrix(f.linear, rate, PlatformGains(f.linear, 3, 3u));
  } catch (const InputError& error) {
    message = error.what();
  }
  EXPECT_EQ(message, "gains.K_V: expected 6 × 6, got 6 × 3");
}

TEST(PlatformSensors, MinVibrationHasTheRotationRowsAndTheMomentImpulses) {
  const Fixture f = MakeFixture(0);
  const ActuatorModel rate{ActuatorKind::kRate, 0.0};
  VibrationWeights w;
  const Eigen::MatrixXd x0 = DisturbanceDirections(f.linear, rate, w, {});
  ASSERT_EQ(x0.cols(), 6);  // forces x y z, moments x y z
  const int n = f.linear.num_dofs(), e = f.linear.ee_dof;
  // A unit moment impulse about z: Δẋ = M⁻¹ e_θz, the generalised force of the moment.
  const Eigen::VectorXd v = f.linear.mass.ldlt().solve(Eigen::VectorXd::Unit(n, e + 5));
  EXPECT_LT((x0.col(5).segment(n, n) - v).cwiseAbs().maxCoeff(), 1e-12 * v.norm());
  const Gains g = PlatformGains(f.linear, 6, 5u);
  const Eigen::MatrixXd cz = PerformanceOutput(f.linear, rate, g, w);
  ASSERT_EQ(cz.rows(), 6 + 2 * f.linear.num_cables());
  EXPECT_EQ(cz(3, e + 3), w.rotation);
  // J is linear in the rotation weight squared and in each direction weight.
  VibrationWeights translational = w;
  translational.rotation = 0.0;
  translational.moment_x = translational.moment_y = translational.moment_z = 0.0;
  VibrationWeights rotational = translational;
  rotational.rotation = 2.0;
  const double j0 = VibrationEnergy(f.linear, rate, g, translational, {});
  const double j2 = VibrationEnergy(f.linear, rate, g, rotational, {});
  VibrationWeights one = translational;
  one.rotation = 1.0;
  const double j1 = VibrationEnergy(f.linear, rate, g, one, {});
  ASSERT_TRUE(std::isfinite(j0) && j1 > j0);
  // To the Lyapunov solves' accuracy (about 1e-13 J): the rotation's share is ~1e-6 of J here.
  EXPECT_NEAR(j2 - j0, 4.0 * (j1 - j0), 1e-11 * j2);
}

TEST(PlatformSensors, MinVibrationGradientMatchesCentralDifferencesInEveryColumn) {
  const Fixture f = MakeFixture(1);
  const ActuatorModel rate{ActuatorKind::kRate, 0.0};
  const int N = f.linear.num_cables();
  VibrationWeights w;
  w.moment_y = 3.0;
  w.rotation = 0.5;
  const Eigen::VectorXd length_rate = Eigen::VectorXd::LinSpaced(N, -0.1, 0.12);
  EnergyEvaluator evaluator(f.linear, PhysicalPlant(f.linear, kVelocity), rate, w, length_rate);
  const Gains g = PlatformGains(f.linear, 6, 9u);
  const Eigen::MatrixXd K = g.Stacked();
  ASSERT_EQ(K.cols(), N + 6);
  double j = 0.0;
  Eigen::MatrixXd dK;
  Eigen::VectorXd dK_L;
  ASSERT_TRUE(evaluator.Evaluate(K, g.K_L, &j, &dK, &dK_L));
  const int m = static_cast<int>(K.size());
  Eigen::VectorXd x(m);
  x = Eigen::Map<const Eigen::VectorXd>(K.data(), m);
  auto cost = [&](const Eigen::VectorXd& y) {
    double value = NAN;
    EXPECT_TRUE(evaluator.Evaluate(Eigen::Map<const Eigen::MatrixXd>(y.data(), N, N + 6), g.K_L, &value,
                                   nullptr, nullptr));
    return Eigen::VectorXd::Constant(1, value);
  };
  // Steps of about 6e-4 of each block's size (K_T ~ 20/d_ref, K_V ~ 0.02): FdStep's floor of 1
  // would step K_T by several per cent, and steps 100× smaller drown J's change in rounding.
  Eigen::VectorXd scale(m);
  scale.head(N * N).setConstant(2000.0 / f.linear.feedthrough.cwiseAbs().mean());
  scale.tail(6 * N).setConstant(2.0);
  const Eigen::MatrixXd fd = testing::CentralDifferences(cost, x, scale);
  const Eigen::Map<const Eigen::VectorXd> analytic(dK.data(), m);
  EXPECT_TRUE(testing::MatricesNear(analytic.transpose(), fd, 1e-6));
  EXPECT_GT(analytic.tail(3 * N).cwiseAbs().maxCoeff(), 0.0);  // the angular columns matter
}

}  // namespace
}  // namespace cdpm::detail
