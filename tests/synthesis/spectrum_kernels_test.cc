// Two of Spectrum's kernels, which must keep its results bit for bit. It forms the mode shapes
// Δx = P x_p over the leading nonzero columns of P alone (DisplacementColumns): the product must
// equal the full one bit for bit, at the shapes of the
// reduced modal plants (222 dof, 27–39 kept modes: 54–78 columns, half of them zero) and around
// the 128-column limit of Eigen's one-block product.
#include <random>
#include <string>

#include <Eigen/Core>
#include <Eigen/LU>
#include <gtest/gtest.h>

#include "cdpm/design/same_bits.h"
#include "spectrum.h"

namespace cdpm {
namespace {

Eigen::MatrixXd RandomMatrix(int rows, int cols, std::mt19937* rng) {
  std::normal_distribution<double> normal;
  Eigen::MatrixXd m(rows, cols);
  for (int j = 0; j < cols; ++j) {
    for (int i = 0; i < rows; ++i) m(i, j) = normal(*rng) * std::exp(3.0 * normal(*rng));
  }
  return m;
}

Eigen::VectorXcd RandomComplex(int size, std::mt19937* rng) {
  return RandomMatrix(size, 1, rng).cast<std::complex<double>>() +
         std::complex<double>(0.0, 1.0) * RandomMatrix(size, 1, rng).cast<std::complex<double>>();
}

TEST(SpectrumKernelsTest, TrailingZeroColumnsDroppedBitForBit) {
  std::mt19937 rng(14);
  for (const int rows : {30, 222, 453}) {
    for (const int kept : {1, 9, 27, 39, 63}) {
      const int cols = 2 * kept;  // a modal plant: [Φ Ω⁻¹, 0]
      Eigen::MatrixXd p = Eigen::MatrixXd::Zero(rows, cols);
      p.leftCols(kept) = RandomMatrix(rows, kept, &rng);
      const int used = detail::DisplacementColumns(p);
      ASSERT_EQ(used, kept) << rows << " x " << cols;
      for (int trial = 0; trial < 20; ++trial) {
        const Eigen::VectorXcd x = RandomComplex(cols + 8, &rng);  // + the winch states
        const Eigen::VectorXcd full = p * x.head(cols);
        const Eigen::VectorXcd trimmed = p.leftCols(used) * x.head(used);
        ASSERT_TRUE(SameBits(full, trimmed)) << rows << " x " << cols << ", trial " << trial;
      }
    }
  }
}

TEST(SpectrumKernelsTest, KeepsEveryColumnFrom128On) {
  std::mt19937 rng(7);
  Eigen::MatrixXd p = Eigen::MatrixXd::Zero(50, 130);
  p.leftCols(40) = RandomMatrix(50, 40, &rng);
  EXPECT_EQ(detail::DisplacementColumns(p), 130);
  // The physical plant [I, 0] of a 222-dof model: 444 columns, all kept.
  Eigen::MatrixXd physical = Eigen::MatrixXd::Zero(222, 444);
  physical.leftCols(222).setIdentity();
  EXPECT_EQ(detail::DisplacementColumns(physical), 444);
  // A zero column inside the nonzero part is kept; only the trailing ones go.
  Eigen::MatrixXd gap = Eigen::MatrixXd::Zero(10, 8);
  gap.col(0).setOnes();
  gap.col(3).setOnes();
  EXPECT_EQ(detail::DisplacementColumns(gap), 4);
  EXPECT_EQ(detail::DisplacementColumns(Eigen::MatrixXd::Zero(5, 6)), 0);
}

// The left eigenvectors of Spectrum::Sensitivities: its LU solve must be PartialPivLU's bit for
// bit (random complex matrices of the reduced models' sizes and an eigenvector-like graded one),
// and solve (checked independently: the residual).
TEST(SpectrumKernelsTest, TransposedSolveIsPartialPivLusBitForBit) {
  std::mt19937 rng(3);
  for (const int n : {1, 2, 17, 62, 86, 131}) {
    Eigen::MatrixXcd a(n, n);
    for (int j = 0; j < n; ++j) a.col(j) = RandomComplex(n, &rng) * std::pow(10.0, (j % 7) - 3);
    Eigen::MatrixXcd b = Eigen::MatrixXcd::Zero(n, std::min(n, 5));
    for (int i = 0; i < b.cols(); ++i) b((7 * i) % n, i) = 1.0;
    const Eigen::MatrixXcd expected = Eigen::PartialPivLU<Eigen::MatrixXcd>(a).transpose().solve(b);
    const Eigen::MatrixXcd actual = detail::SolveTransposed(a, b);
    EXPECT_TRUE(SameBits(expected, actual)) << "n = " << n;
    EXPECT_LT((a.transpose() * actual - b).norm(), 1e-8 * a.norm() * actual.norm()) << "n = " << n;
  }
}

}  // namespace
}  // namespace cdpm
