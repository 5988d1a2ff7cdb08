#include "cdpm/design/linearization.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <memory>

#include "cdpm/design/fe_forces.h"
#include "cdpm/design/inverse_kinematics.h"
#include "model_test_util.h"

namespace cdpm {
namespace {

using testing::CentralDifferences;
using testing::MatricesNear;

// Every derivative of model.md §4 against central differences of the nonlinear model at a
// generic, non-symmetric equilibrium (p = (3.1, −2.4, 0.7), sag-compensated lengths).
class LinearizationOnLayout : public ::testing::TestWithParam<int> {
 protected:
  void SetUp() override {
    RobotDescription robot = testing::TestLayout(GetParam());
    robot.rayleigh_alpha = 0.03;
    robot.rayleigh_beta = 2e-4;
    model_ = std::make_unique<FeModel>(robot);
    eq_ = SolveInverseKinematics(*model_, {3.1, -2.4, 0.7}, Eigen::Vector3d::Zero(), IkMethod::kSag);
    lm_ = Linearize(*model_, eq_);
  }
  std::unique_ptr<FeModel> model_;
  Equilibrium eq_;
  LinearModel lm_;
};

TEST_P(LinearizationOnLayout, StiffnessMatchesDifferences) {
  const Eigen::MatrixXd fd = -CentralDifferences(
      [&](const Eigen::VectorXd& x) {
        Eigen::VectorXd F;
        ComputeForces(*model_, x, eq_.L, &F);
        return F;
      },
      eq_.x);
  EXPECT_TRUE(MatricesNear(lm_.stiffness, fd, 1e-7));
  Eigen::SparseMatrix<double> Ks;
  ComputeForcesSparse(*model_, eq_.x, eq_.L, nullptr, &Ks);
  EXPECT_TRUE(MatricesNear(Eigen::MatrixXd(Ks), fd, 1e-7));
}

TEST_P(LinearizationOnLayout, InputMatchesDifferences) {
  const Eigen::MatrixXd fd = CentralDifferences(
      [&](const Eigen::VectorXd& L) {
        Eigen::VectorXd F;
        ComputeForces(*model_, eq_.x, L, &F);
        return F;
      },
      eq_.L);
  EXPECT_TRUE(MatricesNear(lm_.input, fd, 1e-7));
}

TEST_P(LinearizationOnLayout, OutputAndFeedthroughMatchDifferences) {
  const Eigen::MatrixXd fd_x = CentralDifferences(
      [&](const Eigen::VectorXd& x) { return EeEndTensions(*model_, x, eq_.L); }, eq_.x);
  EXPECT_TRUE(MatricesNear(lm_.output, fd_x, 1e-7));
  const Eigen::MatrixXd fd_L = CentralDifferences(
      [&](const Eigen::VectorXd& L) { return EeEndTensions(*model_, eq_.x, L); }, eq_.L);
  // D is diagonal: the differences' off-diagonal entries vanish.
  EXPECT_TRUE(MatricesNear(Eigen::MatrixXd(lm_.feedthrough.asDiagonal()), fd_L, 1e-7));
}

TEST_P(LinearizationOnLayout, RayleighDampingAndMetadata) {
  EXPECT_TRUE(MatricesNear(lm_.damping, 0.03 * lm_.mass + 2e-4 * lm_.stiffness, 1e-15));
  EXPECT_TRUE(MatricesNear(lm_.mass, MassMatrix(*model_, eq_.L), 0.0));
  EXPECT_TRUE(MatricesNear(lm_.participation_weight, MassMatrixDiagonal(*model_, eq_.L), 0.0));
  EXPECT_EQ(lm_.ee_dof, model_->ee_dof());
  EXPECT_EQ(lm_.num_dofs(), model_->num_dofs());
  EXPECT_EQ(lm_.num_cables(), model_->num_cables());
  // At a stable equilibrium K is symmetric positive definite.
  EXPECT_TRUE(MatricesNear(lm_.stiffness, lm_.stiffness.transpose(), 1e-15));
  EXPECT_EQ(Eigen::LLT<Eigen::MatrixXd>(lm_.stiffness).info(), Eigen::Success);
}

INSTANTIATE_TEST_SUITE_P(Layouts, LinearizationOnLayout, ::testing::Values(0, 1, 2));

}  // namespace
}  // namespace cdpm
