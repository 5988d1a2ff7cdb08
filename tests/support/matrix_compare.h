#pragma once
// Eigen comparisons for GoogleTest that print expected, actual and difference on failure.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>

namespace cdpm::testing {

// ‖actual − expected‖ / max(‖expected‖, floor) <= rel_tol, and actual finite. On failure the
// message has the relative error and (up to 400 entries) expected, actual and their difference.
inline ::testing::AssertionResult MatricesNear(const Eigen::MatrixXd& actual,
                                               const Eigen::MatrixXd& expected, double rel_tol,
                                               double floor = 1e-12) {
  if (actual.rows() != expected.rows() || actual.cols() != expected.cols()) {
    return ::testing::AssertionFailure() << "size " << actual.rows() << "x" << actual.cols()
                                         << " vs " << expected.rows() << "x" << expected.cols();
  }
  const double err = (actual - expected).norm() / std::max(expected.norm(), floor);
  if (actual.allFinite() && err <= rel_tol) return ::testing::AssertionSuccess();
  Eigen::IOFormat f(4, 0, " ", "\n");
  auto failure = ::testing::AssertionFailure() << "relative error " << err << " > " << rel_tol;
  if (actual.size() <= 400) {
    failure << "\nexpected:\n" << expected.format(f) << "\nactual:\n" << actual.format(f)
            << "\ndifference:\n" << (actual - expected).format(f);
  }
  return failure;
}

}  // namespace cdpm::testing
