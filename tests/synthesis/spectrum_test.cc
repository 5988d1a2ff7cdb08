// ProductWithComplex must give Eigen's `P * v` (real P, complex v) bit for bit: the modes' EE
// participations, hence the stored schedules, depend on it. Independently of Eigen: it is the
// product of P with the real and imaginary parts.
#include "spectrum.h"

#include <cstring>
#include <random>
#include <string>

#include <gtest/gtest.h>

namespace cdpm {
namespace {

TEST(SpectrumTest, ProductWithComplexMatchesEigenBitForBit) {
  std::mt19937 rng(20261222);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Eigen::VectorXcd out;
  // Sizes across Eigen's paths: the paper's modal plant (51 x 26) and full plant (51 x 102),
  // odd row counts, column blocks from 128 columns on (16, or 4 for a row stride >= 4000).
  for (auto [rows, cols] : {std::pair{51, 26}, {51, 102}, {1, 1}, {7, 3}, {51, 127}, {51, 128},
                            {33, 200}, {4001, 131}}) {
    SCOPED_TRACE(std::to_string(rows) + " x " + std::to_string(cols));
    const Eigen::MatrixXd P = Eigen::MatrixXd::NullaryExpr(rows, cols, [&] { return uniform(rng); });
    Eigen::VectorXcd v = Eigen::VectorXcd::NullaryExpr(
        cols, [&] { return std::complex<double>(uniform(rng), uniform(rng)); });
    v(0) = std::complex<double>(v(0).real(), 0.0);  // a real entry, as a real mode has
    const Eigen::VectorXcd expected = P * v;
    detail::ProductWithComplex(P, P.cols(), v.data(), &out);
    ASSERT_EQ(out.size(), expected.size());
    for (Eigen::Index i = 0; i < rows; ++i) {
      ASSERT_EQ(std::memcmp(&expected(i), &out(i), sizeof(out(i))), 0)
          << "row " << i << ": expected " << expected(i) << ", actual " << out(i)
          << ", difference " << expected(i) - out(i);
    }
    const Eigen::VectorXd re = P * v.real(), im = P * v.imag();
    EXPECT_LE((out.real() - re).norm(), 1e-12 * re.norm() + 1e-300);
    EXPECT_LE((out.imag() - im).norm(), 1e-12 * im.norm() + 1e-300);
  }
}

}  // namespace
}  // namespace cdpm
