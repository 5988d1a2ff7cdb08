// RealEigenSolver must give Eigen::EigenSolver's eigenvalues and eigenvectors bit for bit (the
// stored schedules depend on it), and they must be eigenpairs (checked independently: residual).
#include "real_eigen_solver.h"

#include <random>
#include <string>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "synthesis/bit_identical.h"

namespace cdpm {
namespace {

void ExpectEigensTwin(const Eigen::MatrixXd& a, const std::string& what) {
  SCOPED_TRACE(what);
  const Eigen::EigenSolver<Eigen::MatrixXd> eigen(a, /*computeEigenvectors=*/true);
  ASSERT_EQ(eigen.info(), Eigen::Success);
  detail::RealEigenSolver solver;
  ASSERT_TRUE(solver.Compute(a, /*compute_vectors=*/true));
  EXPECT_TRUE(testing::BitIdentical<Eigen::VectorXcd>(eigen.eigenvalues(), solver.eigenvalues()));
  const Eigen::MatrixXcd vectors = solver.eigenvectors();
  EXPECT_TRUE(testing::BitIdentical<Eigen::MatrixXcd>(eigen.eigenvectors(), vectors));
  // Independently of Eigen: A v = λ v, to round-off of ‖A‖.
  const Eigen::MatrixXcd residual =
      a.cast<std::complex<double>>() * vectors - vectors * solver.eigenvalues().asDiagonal();
  EXPECT_LE(residual.norm(), 1e-10 * std::max(1.0, a.norm()));

  const Eigen::EigenSolver<Eigen::MatrixXd> values_only(a, /*computeEigenvectors=*/false);
  detail::RealEigenSolver solver_values;
  ASSERT_TRUE(solver_values.Compute(a, /*compute_vectors=*/false));
  EXPECT_TRUE(testing::BitIdentical<Eigen::VectorXcd>(values_only.eigenvalues(), solver_values.eigenvalues()));
}

TEST(RealEigenSolverTest, RandomMatricesMatchEigenBitForBit) {
  std::mt19937 rng(20261222);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (int n : {1, 2, 3, 4, 5, 8, 18, 19, 40, 106}) {
    for (int trial = 0; trial < 6; ++trial) {
      Eigen::MatrixXd a = Eigen::MatrixXd::NullaryExpr(n, n, [&] { return uniform(rng); });
      if (trial == 1) a = (a + a.transpose()).eval();  // a real spectrum (Givens splits)
      if (trial == 2) {                                // badly scaled rows and columns
        for (int i = 0; i < n; ++i) {
          const double s = std::pow(10.0, 6.0 * uniform(rng));
          a.row(i) *= s;
          a.col(i) /= s;
        }
      }
      if (trial == 3 && n > 2) a.row(n / 2).setZero();  // a zero eigenvalue, deflation inside
      if (trial == 4) a = 1e-3 * a.triangularView<Eigen::Upper>().toDenseMatrix();  // already Schur
      ExpectEigensTwin(a, "n = " + std::to_string(n) + ", trial " + std::to_string(trial));
    }
  }
  ExpectEigensTwin(Eigen::MatrixXd::Zero(4, 4), "zero matrix");
}

// The matrices the design decomposes: the paper case's closed loop (rate actuator, 106 states).
TEST(RealEigenSolverTest, PaperClosedLoopMatchesEigenBitForBit) {
  for (const auto& [name, a] : testing::PaperClosedLoopMatrices()) ExpectEigensTwin(a, name);
}

}  // namespace
}  // namespace cdpm
