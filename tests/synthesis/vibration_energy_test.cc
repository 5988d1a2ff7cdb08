// The min-vibration measure (vibration_energy.h) against closed forms: the single-mode
// oscillator per axis of testing::IffModel with the integral-force-feedback loop (rate) and
// with the seed's length loop plus viscous damping, and its invariance under the plant's
// realisation.
#include "cdpm/design/vibration_energy.h"

#include <cmath>
#include <complex>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "cdpm/design/closed_loop.h"
#include "cdpm/runtime/input_error.h"
#include "synthesis/synthesis_test_models.h"

namespace cdpm {
namespace {

// ∫₀^∞ h(t)² dt of H(s) = (b1 s + b0) / (s³ + a2 s² + a1 s + a0), stable: the closed-form
// solution of the 3×3 Lyapunov equation of its companion realisation (the integral I₃ of the
// classical table, K. J. Åström, Introduction to Stochastic Control Theory, 1970, ch. 5, §4;
// checked here on 1/(s+1)³: 3/16, s/(s+1)³: 1/16).
double I3(double b1, double b0, double a2, double a1, double a0) {
  return (b1 * b1 * a0 + b0 * b0 * a2) / (2.0 * a0 * (a1 * a2 - a0));
}

TEST(VibrationEnergyTest, IntegralTableSelfCheck) {
  EXPECT_NEAR(I3(0, 1, 3, 3, 1), 3.0 / 16.0, 1e-15);
  EXPECT_NEAR(I3(1, 0, 3, 3, 1), 1.0 / 16.0, 1e-15);
}

// Axis a of IffModel under ΔL̇ = g (C x − ΔL) − k_L ΔL (K_T = −g, D = −1, B = 1, M = 1):
// X/F = (s + α)/Δ, ΔL/F = g c/Δ, u/F = g c s/Δ with α = g + k_L, c = Ω² − ω² and
// Δ = s³ + α s² + Ω² s + (α Ω² − g c), F the unit impulse (Δẋ(0) = 1).
double IffAxisEnergy(double big_omega, double small_omega, double g, double k_l,
                     const VibrationWeights& w) {
  const double c = big_omega * big_omega - small_omega * small_omega;
  const double alpha = g + k_l;
  const double a2 = alpha, a1 = big_omega * big_omega, a0 = alpha * a1 - g * c;
  return I3(1.0, alpha, a2, a1, a0) + w.rate * w.rate * I3(g * c, 0.0, a2, a1, a0) +
         w.offset * w.offset * I3(0.0, g * c, a2, a1, a0);
}

TEST(VibrationEnergyTest, IffOscillatorMatchesClosedForm) {
  const Eigen::Vector3d big(3.0, 4.5, 2.2), small(2.0, 1.5, 1.9);
  const LinearModel model = testing::IffModel(big, small);
  const Eigen::Vector3d g(1.7, 4.0, 0.6), k_l(0.3, 1.1, 0.05);
  Gains gains{Eigen::MatrixXd((-g).asDiagonal()), k_l};
  VibrationWeights w;
  w.rate = 0.3;
  w.offset = 0.7;
  w.impulse_x = 1.0;
  w.impulse_y = 2.0;
  w.impulse_z = 0.5;
  w.start = 1.5;
  const Eigen::Vector3d impulse(w.impulse_x, w.impulse_y, w.impulse_z);
  const Eigen::Vector3d length_rate(0.2, -0.1, 0.05);
  double expected_impulses = 0.0, expected_start = 0.0;
  for (int a = 0; a < 3; ++a) {
    const double axis = IffAxisEnergy(big(a), small(a), g(a), k_l(a), w);
    expected_impulses += impulse(a) * axis;
    // Start: Δẋ = K⁻¹ B L̇ = L̇/Ω² on axis a.
    expected_start += w.start * std::pow(length_rate(a) / (big(a) * big(a)), 2) * axis;
  }
  const ActuatorModel rate{};
  EXPECT_NEAR(VibrationEnergy(model, rate, gains, w, {}), expected_impulses,
              1e-12 * expected_impulses);
  EXPECT_NEAR(VibrationEnergy(model, rate, gains, w, length_rate),
              expected_impulses + expected_start, 1e-12 * (expected_impulses + expected_start));
  // Dropping a direction drops its term only.
  VibrationWeights only_y = w;
  only_y.impulse_x = only_y.impulse_z = 0.0;
  EXPECT_NEAR(VibrationEnergy(model, rate, gains, only_y, {}),
              w.impulse_y * IffAxisEnergy(big(1), small(1), g(1), k_l(1), w), 1e-12);
  // X₀: the weighted unit velocities (M = I) and the start's.
  const Eigen::MatrixXd x0 = DisturbanceDirections(model, rate, w, length_rate);
  ASSERT_EQ(x0.rows(), 9);
  ASSERT_EQ(x0.cols(), 4);
  EXPECT_NEAR(x0(4, 1), std::sqrt(2.0), 1e-15);
  EXPECT_NEAR(x0(3, 3), std::sqrt(1.5) * 0.2 / 9.0, 1e-15);
  EXPECT_EQ(x0.bottomRows(3).norm(), 0.0);
}

TEST(VibrationEnergyTest, LengthLoopMatchesClosedForm) {
  // ẍ + c ẋ + Ω² x = ΔL, ΔL = −h C x with h = G / (1 + G D) = G / (1 − G): k = Ω² + h C and,
  // by the 2×2 Lyapunov solution (lyapunov_test.cc), ∫x² = 1/(2 c k) for Δẋ(0) = 1, the ΔL
  // rows adding (w_u² + w_L²) h² C² to x's weight.
  const Eigen::Vector3d big(3.0, 4.5, 2.2), small(2.0, 1.5, 1.9), damping(0.3, 0.2, 0.5);
  LinearModel model = testing::IffModel(big, small);
  model.damping = damping.asDiagonal();
  const Eigen::Vector3d gain(-0.2, 0.3, -0.1);
  Gains gains{Eigen::MatrixXd(gain.asDiagonal()), Eigen::Vector3d::Zero()};
  VibrationWeights w;
  w.rate = 0.4;
  w.offset = 0.9;
  double expected = 0.0;
  for (int a = 0; a < 3; ++a) {
    const double c = big(a) * big(a) - small(a) * small(a);
    const double h = gain(a) / (1.0 - gain(a));
    const double k = big(a) * big(a) + h * c;
    expected += (1.0 + (w.rate * w.rate + w.offset * w.offset) * h * h * c * c) /
                (2.0 * damping(a) * k);
  }
  EXPECT_NEAR(VibrationEnergy(model, ActuatorModel{ActuatorKind::kLength, 0.0}, gains, w, {}),
              expected, 1e-12 * expected);
}

TEST(VibrationEnergyTest, UnstableIsInfiniteAndBadInputThrows) {
  const LinearModel model = testing::IffModel({3.0, 4.5, 2.2}, {2.0, 1.5, 1.9});
  Gains destabilising{Eigen::MatrixXd(2.0 * Eigen::MatrixXd::Identity(3, 3)),
                      Eigen::Vector3d::Zero()};  // positive feedback: g < 0
  EXPECT_TRUE(std::isinf(VibrationEnergy(model, ActuatorModel{}, destabilising, {}, {})));
  Gains ok{Eigen::MatrixXd(-Eigen::MatrixXd::Identity(3, 3)), Eigen::Vector3d::Ones()};
  EXPECT_THROW(VibrationEnergy(model, ActuatorModel{}, ok, {}, Eigen::Vector2d(1, 2)), InputError);
  VibrationWeights negative;
  negative.rate = -1.0;
  EXPECT_THROW(VibrationEnergy(model, ActuatorModel{}, ok, negative, {}), InputError);
  VibrationWeights none;
  none.impulse_x = none.impulse_y = none.impulse_z = none.start = 0.0;
  EXPECT_THROW(none.Validate(), InputError);
}

// The start direction's tension rows (w_T > 0, rate): J(w_T) − J(0) = w_T² ∫₀^∞ ‖ΔT(t)‖² dt along
// the start direction alone (the impulses' z has no tension rows), the integral from the closed
// loop's eigendecomposition instead of a Lyapunov equation: with ΔT(t) = Σⱼ aⱼ e^{λⱼ t},
// ∫ ΔT ΔT* dt = Σⱼₖ aⱼ āₖ / −(λⱼ + λ̄ₖ).
TEST(VibrationEnergyTest, TensionRowsAddTheTensionsEnergy) {
  const LinearModel model = testing::PaperLinearModel({0.7, -0.4, 0.2}, 2, 1e-4);
  const int N = model.num_cables(), n = model.num_dofs();
  const ActuatorModel actuator;  // rate, τ = 0: s = [Δx; Δẋ; ΔL]
  const Gains gains{Eigen::MatrixXd(-2e-4 * Eigen::MatrixXd::Identity(N, N)), Eigen::VectorXd::Constant(N, 5.0)};
  const Eigen::Vector4d length_rate(0.2, -0.1, -0.15, 0.05);
  VibrationWeights w;
  const double j0 = VibrationEnergy(model, actuator, gains, w, length_rate);
  w.tension = 3e-4;
  const double jt = VibrationEnergy(model, actuator, gains, w, length_rate);

  Eigen::MatrixXd tension = Eigen::MatrixXd::Zero(N, 2 * n + N);  // ΔT = C Δx + D ΔL
  tension.leftCols(n) = model.output;
  tension.rightCols(N) = model.feedthrough.asDiagonal();
  const Eigen::EigenSolver<Eigen::MatrixXd> eig(ClosedLoopMatrix(model, actuator, gains));
  const Eigen::MatrixXcd v = eig.eigenvectors();
  const Eigen::VectorXcd lambda = eig.eigenvalues();
  const Eigen::MatrixXcd modal_output = tension * v;
  const Eigen::MatrixXcd start = v.partialPivLu().solve(
      DisturbanceDirections(model, actuator, w, length_rate).cast<std::complex<double>>());
  double integral = 0.0;
  for (int d = start.cols() - 1; d < start.cols(); ++d) {  // the start: the last direction
    for (int row = 0; row < N; ++row) {
      const Eigen::VectorXcd a = modal_output.row(row).transpose().cwiseProduct(start.col(d));
      for (int j = 0; j < a.size(); ++j)
        for (int k = 0; k < a.size(); ++k)
          integral += (a(j) * std::conj(a(k)) / -(lambda(j) + std::conj(lambda(k)))).real();
    }
  }
  ASSERT_GT(jt - j0, 0.01 * j0);  // the rows really weigh in
  EXPECT_NEAR(jt - j0, w.tension * w.tension * integral, 1e-7 * jt);
  VibrationWeights impulses_only = w;  // no start direction: w_T changes nothing
  EXPECT_EQ(VibrationEnergy(model, actuator, gains, impulses_only, {}),
            VibrationEnergy(model, actuator, gains, VibrationWeights{}, {}));

  // ΔT depends on the gains for length (ΔL = −(I + K D)⁻¹ K C Δx): refused in one line.
  const Gains length_gains{Eigen::MatrixXd(-1e-6 * Eigen::MatrixXd::Identity(N, N)), Eigen::VectorXd::Zero(N)};
  try {
    VibrationEnergy(model, ActuatorModel{ActuatorKind::kLength, 0.0}, length_gains, w, length_rate);
    ADD_FAILURE() << "a tension weight with the length actuator was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("synthesis.vibration.tension"), std::string::npos) << e.what();
  }
  w.tension = -1.0;
  EXPECT_THROW(w.Validate(), InputError);
}

}  // namespace
}  // namespace cdpm
