#pragma once
// Shared by the tests of the bit-for-bit ports of Eigen's decompositions (real_eigen_solver,
// hessenberg_reduction): an entrywise bit comparison that prints the first difference, and the
// paper case's closed-loop matrices they are checked on.
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "cdpm/design/closed_loop.h"
#include "synthesis/synthesis_test_models.h"

namespace cdpm::testing {

template <typename M>
::testing::AssertionResult BitIdentical(const M& expected, const M& actual) {
  if (expected.rows() != actual.rows() || expected.cols() != actual.cols()) {
    return ::testing::AssertionFailure() << "sizes differ";
  }
  for (Eigen::Index i = 0; i < expected.size(); ++i) {
    if (std::memcmp(expected.data() + i, actual.data() + i, sizeof(*expected.data())) != 0) {
      return ::testing::AssertionFailure()
             << "entry (" << i % expected.rows() << ", " << i / expected.rows() << "): expected "
             << expected.data()[i] << ", actual " << actual.data()[i] << ", difference "
             << expected.data()[i] - actual.data()[i];
    }
  }
  return ::testing::AssertionSuccess();
}

// The matrices the design decomposes: the paper case's closed loop (rate actuator, 106 states)
// under two decentralised gains, each with its name.
inline std::vector<std::pair<std::string, Eigen::MatrixXd>> PaperClosedLoopMatrices() {
  const LinearModel model = PaperLinearModel(Eigen::Vector3d(1.0, 0.0, 0.0));
  std::vector<std::pair<std::string, Eigen::MatrixXd>> matrices;
  for (double g : {1e-4, 2e-3}) {
    Gains gains;
    gains.K_T = -g * Eigen::MatrixXd::Identity(4, 4);
    gains.K_L = Eigen::VectorXd::Constant(4, 7.0);
    matrices.emplace_back("g = " + std::to_string(g), ClosedLoopMatrix(model, ActuatorModel{}, gains));
  }
  return matrices;
}

}  // namespace cdpm::testing
