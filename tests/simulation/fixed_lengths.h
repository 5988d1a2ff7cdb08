#pragma once
// Test helper: constant unstressed lengths for the simulation's private dynamics.
#include <Eigen/Core>
#include <utility>

#include "fe_dynamics.h"

namespace cdpm::testing {

class FixedLengths final : public detail::LengthProgram {
 public:
  explicit FixedLengths(Eigen::VectorXd L) : L_(std::move(L)) {}
  void Lengths(double, Eigen::VectorXd* L) override { *L = L_; }

 private:
  Eigen::VectorXd L_;
};

}  // namespace cdpm::testing
