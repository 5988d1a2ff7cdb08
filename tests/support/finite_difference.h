#pragma once
// Central finite differences for derivative tests (docs/style.md, Tests that can fail):
// step h = cbrt(eps)·max(|x|, 1), truncation O(h²) balanced against rounding O(eps/h).
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>

namespace cdpm::testing {

inline double FdStep(double x) {
  return std::cbrt(std::numeric_limits<double>::epsilon()) * std::max(std::abs(x), 1.0);
}

// Central differences of f: R^n -> R^m at x, m × n (NaN-filled first, so an unwritten column fails).
// `scale` (optional, per entry): the magnitude below which an entry is not relatively stepped,
// for variables whose natural size is far from 1 (default 1).
template <typename F>
Eigen::MatrixXd CentralDifferences(F&& f, const Eigen::VectorXd& x, const Eigen::VectorXd& scale = {}) {
  Eigen::MatrixXd J;
  for (int j = 0; j < x.size(); ++j) {
    const double s = scale.size() > 0 ? scale[j] : 1.0;
    const double h = s * FdStep(x[j] / s);
    Eigen::VectorXd xp = x, xm = x;
    xp[j] += h;
    xm[j] -= h;
    const Eigen::VectorXd d = (f(xp) - f(xm)) / (2 * h);
    if (j == 0) J.setConstant(d.size(), x.size(), std::numeric_limits<double>::quiet_NaN());
    J.col(j) = d;
  }
  return J;
}

}  // namespace cdpm::testing
