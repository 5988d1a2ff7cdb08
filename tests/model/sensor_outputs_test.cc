#include "cdpm/design/sensor_outputs.h"

#include <gtest/gtest.h>

#include <memory>

#include "cdpm/design/fe_forces.h"
#include "cdpm/design/inverse_kinematics.h"
#include "cdpm/design/linearization.h"
#include "model_test_util.h"

namespace cdpm {
namespace {

using testing::CentralDifferences;
using testing::MatricesNear;

// The sensor rows against central differences of the nonlinear FE tensions (fe_forces.h) at a
// generic, non-symmetric sag-IK equilibrium, on the three test layouts.
class SensorOutputsOnLayout : public ::testing::TestWithParam<int> {
 protected:
  void SetUp() override {
    model_ = std::make_unique<FeModel>(testing::TestLayout(GetParam()));
    eq_ = SolveInverseKinematics(*model_, {3.1, -2.4, 0.7}, Eigen::Vector3d::Zero(), IkMethod::kSag);
    all_.anchor_tension = true;
    all_.ee_velocity = true;
    out_ = ComputeSensorOutputs(*model_, eq_, all_);
  }
  std::unique_ptr<FeModel> model_;
  Equilibrium eq_;
  SensorSet all_;
  SensorOutputs out_;
};

TEST_P(SensorOutputsOnLayout, TensionRowsMatchDifferences) {
  const int N = model_->num_cables();
  ASSERT_EQ(out_.num_outputs(), 3 * N + 3);
  const Eigen::MatrixXd ee_x = CentralDifferences(
      [&](const Eigen::VectorXd& x) { return EeEndTensions(*model_, x, eq_.L); }, eq_.x);
  const Eigen::MatrixXd ee_L = CentralDifferences(
      [&](const Eigen::VectorXd& L) { return EeEndTensions(*model_, eq_.x, L); }, eq_.L);
  const Eigen::MatrixXd an_x = CentralDifferences(
      [&](const Eigen::VectorXd& x) { return AnchorEndTensions(*model_, x, eq_.L); }, eq_.x);
  const Eigen::MatrixXd an_L = CentralDifferences(
      [&](const Eigen::VectorXd& L) { return AnchorEndTensions(*model_, eq_.x, L); }, eq_.L);
  EXPECT_TRUE(MatricesNear(out_.position.topRows(N), ee_x, 1e-7));
  EXPECT_TRUE(MatricesNear(out_.length.topRows(N), ee_L, 1e-7));
  EXPECT_TRUE(MatricesNear(out_.position.middleRows(N, N), an_x, 1e-7));
  EXPECT_TRUE(MatricesNear(out_.length.middleRows(N, N), an_L, 1e-7));
  // The anchor-end element differs from the EE-end one (sag): the rows are not a copy.
  EXPECT_GT((out_.position.middleRows(N, N) - out_.position.topRows(N)).norm(),
            1e-3 * out_.position.topRows(N).norm());
  // Tensions do not depend on velocities.
  EXPECT_EQ(out_.velocity.topRows(2 * N).norm(), 0.0);
}

TEST_P(SensorOutputsOnLayout, EeRowsEqualTheLinearisation) {
  const int N = model_->num_cables();
  const LinearModel lm = Linearize(*model_, eq_);
  EXPECT_TRUE(MatricesNear(out_.position.topRows(N), lm.output, 1e-14));
  EXPECT_TRUE(MatricesNear(out_.length.topRows(N), Eigen::MatrixXd(lm.feedthrough.asDiagonal()), 1e-14));
}

TEST_P(SensorOutputsOnLayout, OffsetAndVelocityRowsSelectTheirStates) {
  const int N = model_->num_cables(), ndof = model_->num_dofs();
  // A random state: the offsets read ΔL, the velocity rows read the EE's Δẋ.
  Eigen::VectorXd dx = Eigen::VectorXd::Random(ndof), dv = Eigen::VectorXd::Random(ndof),
                  dL = Eigen::VectorXd::Random(N);
  Eigen::VectorXd s(2 * ndof + N);
  s << dx, dv, dL;
  const Eigen::VectorXd y = out_.RateStateMatrix() * s;
  EXPECT_TRUE(MatricesNear(y.segment(2 * N, N), dL, 1e-15));
  EXPECT_TRUE(MatricesNear(y.tail(3), dv.segment<3>(model_->ee_dof()), 1e-15));
  EXPECT_EQ(out_.names[0], "T_ee[0]");
  EXPECT_EQ(out_.names[N], "T_anchor[0]");
  EXPECT_EQ(out_.names[2 * N], "dL[0]");
  EXPECT_EQ(out_.names.back(), "v_ee.z");
}

INSTANTIATE_TEST_SUITE_P(Layouts, SensorOutputsOnLayout, ::testing::Values(0, 1, 2));

TEST(SensorSetTest, BlocksAndNames) {
  const FeModel model(testing::TestLayout(0));
  const Equilibrium eq =
      SolveInverseKinematics(model, {1.0, 0.0, 0.0}, Eigen::Vector3d::Zero(), IkMethod::kSag);
  SensorSet today;  // EE tensions and winch offsets
  EXPECT_EQ(today.Name(), "ee-tension+winch");
  EXPECT_EQ(ComputeSensorOutputs(model, eq, today).num_outputs(), 8);
  SensorSet offsets_only{false, false, false};
  EXPECT_EQ(offsets_only.Name(), "winch");
  const SensorOutputs o = ComputeSensorOutputs(model, eq, offsets_only);
  EXPECT_TRUE(MatricesNear(o.length, Eigen::MatrixXd::Identity(4, 4), 0.0));
  EXPECT_EQ(o.position.norm(), 0.0);
  SensorSet full{true, true, true};
  EXPECT_EQ(full.Name(), "ee-tension+anchor-tension+winch+ee-velocity");
  EXPECT_EQ(ComputeSensorOutputs(model, eq, full).num_outputs(), 15);
}

}  // namespace
}  // namespace cdpm
