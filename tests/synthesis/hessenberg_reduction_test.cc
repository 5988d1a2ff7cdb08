// HessenbergReduction must give Eigen::HessenbergDecomposition's matrixH() and matrixQ() bit for
// bit (RealEigenSolver's results, hence the stored schedules, depend on it), and they must be a
// Hessenberg similarity (checked independently: Q orthogonal, Q H Qᵀ = A).
#include "hessenberg_reduction.h"

#include <cmath>
#include <random>
#include <string>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "synthesis/bit_identical.h"

namespace cdpm {
namespace {

void ExpectEigensTwin(const Eigen::MatrixXd& a, const std::string& what) {
  SCOPED_TRACE(what);
  const Eigen::HessenbergDecomposition<Eigen::MatrixXd> eigen(a);
  const Eigen::MatrixXd eigen_h = eigen.matrixH();
  const Eigen::MatrixXd eigen_q = eigen.matrixQ();
  detail::HessenbergReduction reduction;
  Eigen::MatrixXd h = a, q;
  reduction.Compute(&h, &q);
  EXPECT_TRUE(testing::BitIdentical(eigen_h, h));
  EXPECT_TRUE(testing::BitIdentical(eigen_q, q));
  Eigen::MatrixXd h_only = a;
  reduction.Compute(&h_only, nullptr);  // reused, and without Q
  EXPECT_TRUE(testing::BitIdentical(eigen_h, h_only));
  // Independently of Eigen: Hessenberg, Q orthogonal, A = Q H Qᵀ to round-off of ‖A‖.
  for (Eigen::Index j = 0; j < h.cols(); ++j) {
    for (Eigen::Index i = j + 2; i < h.rows(); ++i) ASSERT_EQ(h(i, j), 0.0) << i << ", " << j;
  }
  const Eigen::Index n = a.rows();
  EXPECT_LE((q.transpose() * q - Eigen::MatrixXd::Identity(n, n)).norm(), 1e-13 * std::max<double>(1, n));
  EXPECT_LE((q * h * q.transpose() - a).norm(), 1e-13 * std::max<double>(1, n) * std::max(1.0, a.norm()));
}

// Sizes across Eigen's paths: one by one below 49 reflectors and by blocks above, the row dot's
// odd tail, column blocks of the row product from 128 columns on.
TEST(HessenbergReductionTest, RandomMatricesMatchEigenBitForBit) {
  std::mt19937 rng(20261222);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (int n : {1, 2, 3, 4, 5, 8, 29, 30, 48, 49, 50, 51, 106, 131, 140}) {
    for (int trial = 0; trial < 4; ++trial) {
      Eigen::MatrixXd a = Eigen::MatrixXd::NullaryExpr(n, n, [&] { return uniform(rng); });
      if (trial == 1) {  // badly scaled rows and columns
        for (int i = 0; i < n; ++i) {
          const double s = std::pow(10.0, 6.0 * uniform(rng));
          a.row(i) *= s;
          a.col(i) /= s;
        }
      }
      if (trial == 2 && n > 2) a.col(n / 3).setZero();  // a reflector with τ = 0
      if (trial == 3) a = a.triangularView<Eigen::Upper>().toDenseMatrix();  // already Hessenberg
      ExpectEigensTwin(a, "n = " + std::to_string(n) + ", trial " + std::to_string(trial));
    }
  }
  ExpectEigensTwin(Eigen::MatrixXd::Zero(4, 4), "zero matrix");
}

// The matrices the design decomposes: the paper case's closed loop (rate actuator, 106 states).
TEST(HessenbergReductionTest, PaperClosedLoopMatchesEigenBitForBit) {
  for (const auto& [name, a] : testing::PaperClosedLoopMatrices()) ExpectEigensTwin(a, name);
}

}  // namespace
}  // namespace cdpm
