// The Lyapunov solver (lyapunov.h): residuals of both forms on random stable matrices, a 2×2
// closed form, and the refusal of a singular equation.
#include "cdpm/design/lyapunov.h"

#include <random>

#include <gtest/gtest.h>

#include "support/matrix_compare.h"

namespace cdpm {
namespace {

// A random real matrix shifted so that its spectral abscissa is −margin (with complex pairs).
Eigen::MatrixXd RandomStable(int n, unsigned seed, double margin) {
  std::mt19937 random(seed);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd a(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) a(i, j) = normal(random);
  const double abscissa = Eigen::EigenSolver<Eigen::MatrixXd>(a).eigenvalues().real().maxCoeff();
  return a - (abscissa + margin) * Eigen::MatrixXd::Identity(n, n);
}

TEST(LyapunovTest, BothFormsHaveSmallResiduals) {
  for (int n : {1, 3, 12, 60}) {
    const Eigen::MatrixXd a = RandomStable(n, 7 + n, 0.1);
    Eigen::MatrixXd b = Eigen::MatrixXd::Random(n, 2);
    const Eigen::MatrixXd q = b * b.transpose();
    const LyapunovSolver solver(a);
    ASSERT_TRUE(solver.ok());
    Eigen::MatrixXd p, s;
    ASSERT_TRUE(solver.SolveObservability(q, &p));
    ASSERT_TRUE(solver.SolveControllability(q, &s));
    EXPECT_LT(LyapunovResidual(a, p, q), 1e-13) << "n = " << n;
    // A S + S Aᵀ + Q = 0 is the observability form of Aᵀ.
    EXPECT_LT(LyapunovResidual(a.transpose(), s, q), 1e-13) << "n = " << n;
    // Positive semidefinite (A stable, Q >= 0): the smallest eigenvalue is >= −rounding.
    const double scale = p.norm();
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(p).eigenvalues().minCoeff(),
              -1e-12 * scale);
    // Not symmetric inputs of the wrong kind would break this: P is symmetric by construction.
    EXPECT_LT((p - p.transpose()).norm(), 1e-15 * scale + 1e-300);
  }
}

TEST(LyapunovTest, DampedOscillatorClosedForm) {
  // ẍ + c ẋ + k x = 0, Q = diag(q, 0): by hand from the three entries of Aᵀ P + P A = −Q,
  // p12 = q/(2k), p22 = q/(2kc), p11 = q/(2c) + c q/(2k).
  const double k = 3.7, c = 0.45, q = 2.0;
  Eigen::Matrix2d a;
  a << 0.0, 1.0, -k, -c;
  Eigen::Matrix2d expected;
  expected << q / (2 * c) + c * q / (2 * k), q / (2 * k), q / (2 * k), q / (2 * k * c);
  Eigen::MatrixXd p;
  ASSERT_TRUE(LyapunovSolver(a).SolveObservability(Eigen::Vector2d(q, 0.0).asDiagonal().toDenseMatrix(), &p));
  EXPECT_TRUE(testing::MatricesNear(p, expected, 1e-13));
}

TEST(LyapunovTest, RefusesAnEigenvalueOnTheImaginaryAxis) {
  Eigen::Matrix2d a;
  a << 0.0, 1.0, -4.0, 0.0;  // λ = ±2i: λ + conj(λ) = 0
  Eigen::MatrixXd p;
  EXPECT_FALSE(LyapunovSolver(a).SolveObservability(Eigen::Matrix2d::Identity(), &p));
}

}  // namespace
}  // namespace cdpm
