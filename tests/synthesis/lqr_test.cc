#include "cdpm/design/lqr.h"

#include <cmath>
#include <complex>
#include <random>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <gtest/gtest.h>

#include "cdpm/runtime/input_error.h"
#include "support/matrix_compare.h"

namespace cdpm {
namespace {

using testing::MatricesNear;
using Complex = std::complex<double>;

// ∫₀^∞ s(t)ᵀ W s(t) dt for ṡ = F s, s(0) = s₀, from the eigen-decomposition of F (independent of
// any Riccati or Lyapunov solve): s(t) = Σ_i v_i e^{λ_i t} c_i with c = V⁻¹ s₀, so the integral is
// Σ_ij conj(c_i) c_j (v_iᴴ W v_j) / −(conj(λ_i) + λ_j). F must be stable and diagonalisable.
double CostIntegral(const Eigen::MatrixXd& F, const Eigen::MatrixXd& W, const Eigen::VectorXd& s0) {
  const Eigen::EigenSolver<Eigen::MatrixXd> eig(F);
  const Eigen::MatrixXcd V = eig.eigenvectors();
  const Eigen::VectorXcd lambda = eig.eigenvalues();
  const Eigen::VectorXcd c = V.partialPivLu().solve(s0.cast<Complex>());
  const Eigen::MatrixXcd VWV = V.adjoint() * W.cast<Complex>() * V;
  Complex total = 0.0;
  for (int i = 0; i < F.rows(); ++i) {
    for (int j = 0; j < F.rows(); ++j) {
      total += std::conj(c(i)) * c(j) * VWV(i, j) / -(std::conj(lambda(i)) + lambda(j));
    }
  }
  return total.real();
}

double Abscissa(const Eigen::MatrixXd& F) {
  return Eigen::EigenSolver<Eigen::MatrixXd>(F, false).eigenvalues().real().maxCoeff();
}

// Scalar plant ṡ = a s + b u, J = ∫ q s² + r u²: the Riccati equation 2 a p − p² b²/r + q = 0 has
// the stabilising root p = r (a + sqrt(a² + b² q / r)) / b² (Anderson & Moore, "Optimal Control",
// §3.3), for an unstable and a stable a.
TEST(LqrTest, ScalarClosedForm) {
  for (double a : {0.7, -1.3}) {
    const double b = 2.0, q = 3.0, r = 0.5;
    const LqrSolution sol = SolveLqr(Eigen::MatrixXd::Constant(1, 1, a), Eigen::MatrixXd::Constant(1, 1, b),
                                     Eigen::MatrixXd::Constant(1, 1, q), Eigen::MatrixXd::Constant(1, 1, r));
    ASSERT_TRUE(sol.solved()) << sol.message;
    const double p = r * (a + std::sqrt(a * a + b * b * q / r)) / (b * b);
    EXPECT_NEAR(sol.P(0, 0), p, 1e-12 * p);
    EXPECT_NEAR(sol.K(0, 0), b * p / r, 1e-12 * b * p / r);
    EXPECT_NEAR(sol.closed_loop_abscissa, a - b * b * p / r, 1e-12);
    EXPECT_LT(sol.closed_loop_abscissa, 0.0);
  }
}

// Double integrator s̈ = u, Q = I, R = 1: by hand from the three scalar Riccati equations
// (−p₂² + 1 = 0, p₁ − p₂ p₃ = 0, 2 p₂ − p₃² + 1 = 0), P = [[√3, 1], [1, √3]], K = [1, √3]
// (closed loop s² + √3 s + 1: ζ = √3/2).
TEST(LqrTest, DoubleIntegratorClosedForm) {
  Eigen::Matrix2d A;
  A << 0, 1, 0, 0;
  const Eigen::Vector2d B(0, 1);
  const LqrSolution sol = SolveLqr(A, B, Eigen::Matrix2d::Identity(), Eigen::MatrixXd::Identity(1, 1));
  ASSERT_TRUE(sol.solved()) << sol.message;
  Eigen::Matrix2d P;
  P << std::sqrt(3.0), 1, 1, std::sqrt(3.0);
  EXPECT_TRUE(MatricesNear(sol.P, P, 1e-12));
  EXPECT_TRUE(MatricesNear(sol.K, Eigen::RowVector2d(1, std::sqrt(3.0)), 1e-12));
}

// A generic plant (seeded): unstable A, 2 inputs, a rank-3 state weight Q = CᵀC (detectable, not
// definite), mixed-scale R. Checks the Riccati residual, strict stability of A − B K, that s₀ᵀ P s₀
// equals the closed-loop cost integral computed from the eigen-decomposition of A − B K, and
// optimality: any other stabilising gain K + εΔ costs more.
TEST(LqrTest, GenericPlantResidualStabilityCostAndOptimality) {
  std::mt19937 rng(20261215);
  std::normal_distribution<double> normal;
  const int n = 6, m = 2;
  Eigen::MatrixXd A(n, n), B(n, m), C(3, n);
  for (int i = 0; i < A.size(); ++i) A.data()[i] = normal(rng);
  for (int i = 0; i < B.size(); ++i) B.data()[i] = normal(rng);
  for (int i = 0; i < C.size(); ++i) C.data()[i] = normal(rng);
  A.diagonal().array() += 0.5;  // make sure some eigenvalues are unstable
  ASSERT_GT(Abscissa(A), 0.0);
  const Eigen::MatrixXd Q = C.transpose() * C;
  Eigen::Matrix2d R;
  R << 0.3, 0.1, 0.1, 2.0;
  const LqrSolution sol = SolveLqr(A, B, Q, R);
  ASSERT_TRUE(sol.solved()) << sol.message;
  const Eigen::MatrixXd residual =
      A.transpose() * sol.P + sol.P * A - sol.P * B * R.inverse() * B.transpose() * sol.P + Q;
  EXPECT_LT(residual.norm(), 1e-10 * (Q.norm() + sol.P.norm()));
  EXPECT_LT(sol.relative_residual, 1e-12);
  EXPECT_TRUE(MatricesNear(sol.P, sol.P.transpose(), 1e-14));
  EXPECT_TRUE(MatricesNear(sol.K, R.inverse() * B.transpose() * sol.P, 1e-12));
  const Eigen::MatrixXd F = A - B * sol.K;
  EXPECT_LT(Abscissa(F), 0.0);
  EXPECT_NEAR(sol.closed_loop_abscissa, Abscissa(F), 1e-12);

  const Eigen::MatrixXd W = Q + sol.K.transpose() * R * sol.K;
  Eigen::MatrixXd Delta(m, n);
  for (int i = 0; i < Delta.size(); ++i) Delta.data()[i] = normal(rng);
  for (int trial = 0; trial < 3; ++trial) {
    Eigen::VectorXd s0(n);
    for (int i = 0; i < n; ++i) s0(i) = normal(rng);
    const double J = s0.dot(sol.P * s0);
    EXPECT_NEAR(CostIntegral(F, W, s0), J, 1e-9 * J);
    for (double eps : {1e-2, -1e-2}) {
      const Eigen::MatrixXd K2 = sol.K + eps * Delta;
      ASSERT_LT(Abscissa(A - B * K2), 0.0);
      const double J2 = CostIntegral(A - B * K2, Q + K2.transpose() * R * K2, s0);
      EXPECT_GT(J2, J);
    }
  }
}

// A lightly damped two-mass chain driven through an integrator (the shape of the winch-rate plant:
// s = [x; ẋ; ℓ], u = ℓ̇) with widely different stiffnesses, weighting the first mass and ℓ only:
// the stabilising solution exists (the structure is damped, the integrator is weighted), and its
// cost matches the independent integral.
TEST(LqrTest, StiffMechanicalPlantThroughAnIntegrator) {
  const double m1 = 2.0, m2 = 0.05, k1 = 40.0, k2 = 4e5, beta = 1e-5;
  Eigen::Matrix2d M, K;
  M << m1, 0, 0, m2;
  K << k1 + k2, -k2, -k2, k2;
  const Eigen::Vector2d b(0.0, k2 * 0.1);  // the "cable" pulls the second mass
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(5, 5), B = Eigen::MatrixXd::Zero(5, 1);
  A.block(0, 2, 2, 2).setIdentity();
  A.block(2, 0, 2, 2) = -M.inverse() * K;
  A.block(2, 2, 2, 2) = -beta * M.inverse() * K;
  A.block(2, 4, 2, 1) = M.inverse() * b;
  B(4, 0) = 1.0;
  Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(5, 5);
  Q(0, 0) = 1e4;
  Q(4, 4) = 1.0;
  for (double r : {1e-6, 1e-2, 1e2}) {
    const LqrSolution sol = SolveLqr(A, B, Q, Eigen::MatrixXd::Constant(1, 1, r));
    ASSERT_TRUE(sol.solved()) << "r = " << r << ": " << sol.message;
    EXPECT_LT(sol.relative_residual, 1e-10) << "r = " << r;
    const Eigen::MatrixXd F = A - B * sol.K;
    EXPECT_LT(Abscissa(F), 0.0);
    const Eigen::VectorXd s0 = (Eigen::VectorXd(5) << 1e-3, 0.0, 0.0, 0.0, 1e-3).finished();
    const double J = s0.dot(sol.P * s0);
    EXPECT_NEAR(CostIntegral(F, Q + sol.K.transpose() * r * sol.K, s0), J, 1e-6 * J) << "r = " << r;
  }
}

// An uncontrollable marginal mode (the prestress mode's situation: λ = 0, not reached by B) has no
// stabilising solution, and the solver says so instead of returning a P.
TEST(LqrTest, UncontrollableMarginalModeIsReported) {
  Eigen::Matrix2d A;
  A << 0, 0, 0, -1;
  const Eigen::Vector2d B(0, 1);
  const LqrSolution sol = SolveLqr(A, B, Eigen::Matrix2d::Identity(), Eigen::MatrixXd::Identity(1, 1));
  EXPECT_EQ(sol.status, LqrStatus::kNoStabilizingSolution);
  EXPECT_FALSE(sol.message.empty());
  EXPECT_STREQ(LqrStatusName(sol.status), "no-stabilizing-solution");
}

TEST(LqrTest, BadInputThrows) {
  const Eigen::Matrix2d A = Eigen::Matrix2d::Identity();
  const Eigen::Vector2d B(0, 1);
  EXPECT_THROW(SolveLqr(A, B, Eigen::Matrix2d::Identity(), -Eigen::MatrixXd::Identity(1, 1)), InputError);
  EXPECT_THROW(SolveLqr(A, B, Eigen::Matrix3d::Identity(), Eigen::MatrixXd::Identity(1, 1)), InputError);
  Eigen::Matrix2d Q;
  Q << 1, 2, 0, 1;
  EXPECT_THROW(SolveLqr(A, B, Q, Eigen::MatrixXd::Identity(1, 1)), InputError);
  Eigen::Matrix2d A_nan = A;
  A_nan(0, 1) = NAN;
  EXPECT_THROW(SolveLqr(A_nan, B, Eigen::Matrix2d::Identity(), Eigen::MatrixXd::Identity(1, 1)), InputError);
}

}  // namespace
}  // namespace cdpm
