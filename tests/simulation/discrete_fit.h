#pragma once
// Test helper: the discrete eigenvalue of a sampled signal made of one (damped) complex pair.
#include <complex>
#include <vector>

#include <Eigen/Dense>

namespace cdpm::testing {

// Fits x_{k+2} = p x_{k+1} + q x_k by least squares and returns the root with Im >= 0 of
// z² − p z − q.
inline std::complex<double> FitDiscretePair(const std::vector<double>& x) {
  const int rows = static_cast<int>(x.size()) - 2;
  Eigen::MatrixXd a(rows, 2);
  Eigen::VectorXd b(rows);
  for (int k = 0; k < rows; ++k) {
    a(k, 0) = x[k + 1];
    a(k, 1) = x[k];
    b[k] = x[k + 2];
  }
  const Eigen::Vector2d pq = a.colPivHouseholderQr().solve(b);
  const std::complex<double> z =
      0.5 * (pq[0] + std::sqrt(std::complex<double>(pq[0] * pq[0] + 4.0 * pq[1])));
  return z.imag() >= 0 ? z : std::conj(z);
}

}  // namespace cdpm::testing
