#include "cdpm/design/fe_forces.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "cdpm/design/cable_element.h"
#include "cdpm/runtime/input_error.h"
#include "model_test_util.h"

namespace cdpm {
namespace {

using testing::CentralDifferences;
using testing::GenericConfiguration;
using testing::MatricesNear;

class ForcesOnLayout : public ::testing::TestWithParam<int> {
 protected:
  RobotDescription Robot() const { return testing::TestLayout(GetParam()); }
};

// K = −∂F/∂x against central differences of F at a generic non-symmetric configuration.
TEST_P(ForcesOnLayout, StiffnessIsMinusTheForceJacobian) {
  const FeModel model(Robot());
  Eigen::VectorXd x, L;
  GenericConfiguration(model, {3.1, -2.4, 0.7}, 7, &x, &L);
  Eigen::MatrixXd K;
  Eigen::VectorXd F;
  ComputeForces(model, x, L, &F, &K);
  const Eigen::MatrixXd fd = -CentralDifferences(
      [&](const Eigen::VectorXd& y) {
        Eigen::VectorXd f;
        ComputeForces(model, y, L, &f);
        return f;
      },
      x);
  EXPECT_TRUE(MatricesNear(K, fd, 1e-7));
  EXPECT_TRUE(MatricesNear(K, K.transpose(), 1e-15));
}

TEST_P(ForcesOnLayout, SparseAndDenseAgree) {
  const FeModel model(Robot());
  Eigen::VectorXd x, L;
  GenericConfiguration(model, {3.1, -2.4, 0.7}, 11, &x, &L);
  Eigen::MatrixXd K;
  Eigen::VectorXd F, Fs;
  Eigen::SparseMatrix<double> Ks;
  ComputeForces(model, x, L, &F, &K);
  ComputeForcesSparse(model, x, L, &Fs, &Ks);
  EXPECT_TRUE(MatricesNear(Eigen::MatrixXd(Ks), K, 1e-15));
  EXPECT_TRUE(MatricesNear(Fs, F, 1e-15));
  // Pattern fixed: a configuration with slack elements keeps the same non-zeros.
  Eigen::SparseMatrix<double> Ks_slack;
  ComputeForcesSparse(model, x, 1.5 * L, nullptr, &Ks_slack);
  EXPECT_EQ(Ks_slack.nonZeros(), Ks.nonZeros());
}

TEST_P(ForcesOnLayout, ForcesAreMinusTheEnergyGradient) {
  const FeModel model(Robot());
  Eigen::VectorXd x, L;
  GenericConfiguration(model, {3.1, -2.4, 0.7}, 5, &x, &L);
  Eigen::VectorXd F;
  ComputeForces(model, x, L, &F);
  const Eigen::MatrixXd grad = CentralDifferences(
      [&](const Eigen::VectorXd& y) {
        return Eigen::VectorXd::Constant(1, ElasticEnergy(model, y, L) + GravityEnergy(model, y, L));
      },
      x);
  EXPECT_TRUE(MatricesNear(-grad.transpose(), F, 1e-7));
}

INSTANTIATE_TEST_SUITE_P(Layouts, ForcesOnLayout, ::testing::Values(0, 1, 2));

TEST(FeModel, DofMapAndValidation) {
  const FeModel model(testing::FiveCableRobot());  // N = 5, n = 3
  EXPECT_EQ(model.num_dofs(), 3 * (5 * 2 + 1));
  EXPECT_EQ(model.ee_dof(), 30);
  EXPECT_EQ(model.NodeDof(0, 0), -1);
  EXPECT_EQ(model.NodeDof(0, 1), 0);
  EXPECT_EQ(model.NodeDof(4, 2), 27);
  EXPECT_EQ(model.NodeDof(2, 3), model.ee_dof());
  RobotDescription bad = PaperRobot();
  bad.cables[1].axial_stiffness = -1.0;
  EXPECT_THROW(FeModel{bad}, InputError);
  EXPECT_THROW(model.CheckLengths(Eigen::VectorXd::Ones(4)), InputError);
}

TEST(CableElement, SlackElementHasNoTensionNorStiffness) {
  const CableElementState s = EvaluateCableElement({0, 0, 0}, {1, 0, 0}, 1.2, 1e5);
  EXPECT_TRUE(s.slack);
  EXPECT_EQ(s.tension, 0.0);
  EXPECT_EQ(s.stiffness.norm(), 0.0);
  EXPECT_EQ(s.dtension_dlength, 0.0);
}

TEST(CableElement, TensionLengthSensitivityMatchesDifferences) {
  const Eigen::Vector3d a(0.3, -1, 2), b(1.9, 0.4, -3);
  const double l = 0.98 * (b - a).norm(), ea = 8.6e5, h = testing::FdStep(l);
  const double fd = (EvaluateCableElement(a, b, l + h, ea).tension -
                     EvaluateCableElement(a, b, l - h, ea).tension) / (2 * h);
  EXPECT_NEAR(EvaluateCableElement(a, b, l, ea).dtension_dlength, fd, 1e-7 * std::abs(fd));
}

TEST(CableElement, ForceOnlyLawIsTheFullLawsForce) {
  // Taut (two stretches) and slack: the same chord, direction, tension and slack, exactly.
  const Eigen::Vector3d a(0.3, -1, 2), b(1.9, 0.4, -3);
  const double chord = (b - a).norm();
  for (const double l : {0.98 * chord, 0.999 * chord, 1.01 * chord}) {
    const CableElementState full = EvaluateCableElement(a, b, l, 8.6e5);
    const CableElementForce force = EvaluateCableElementForce(a, b, l, 8.6e5);
    EXPECT_EQ(force.slack, full.slack) << l;
    EXPECT_EQ(force.chord, full.chord) << l;
    EXPECT_EQ(force.tension, full.tension) << l;
    EXPECT_EQ(force.direction, full.direction) << l;
  }
  EXPECT_TRUE(EvaluateCableElementForce(a, b, 1.01 * chord, 8.6e5).slack);
  EXPECT_GT(EvaluateCableElementForce(a, b, 0.98 * chord, 8.6e5).tension, 0.0);
}

TEST(MassMatrix, ConsistentRowSumsAreTheLumpedMasses) {
  RobotDescription robot = testing::ThreeCableRobot();
  robot.mass_model = MassModel::kConsistent;
  const FeModel model(robot);
  const Eigen::VectorXd L = Eigen::Vector3d(20.0, 25.0, 22.0);
  const Eigen::MatrixXd M = MassMatrix(model, L);
  // Row sums of the full element matrices (anchors included) are the lumped masses; the free
  // rows of node 1 lose the coupling ρ·l/6 to the fixed anchor.
  Eigen::VectorXd expected = MassMatrixDiagonal(model, L);
  for (int i = 0; i < 3; ++i) {
    expected.segment<3>(model.NodeDof(i, 1)).array() -=
        robot.cables[i].mass_per_length * model.ElementLength(L, i) / 6.0;
  }
  EXPECT_TRUE(MatricesNear(M.rowwise().sum(), expected, 1e-15));
  // Lumped total on each of x, y, z: m + Σ ρ_i L_i minus the anchors' halves ρ_i l_i/2.
  double total = robot.ee_mass;
  for (int i = 0; i < 3; ++i) total += robot.cables[i].mass_per_length * L[i] * (1 - 0.5 / 4);
  EXPECT_NEAR(MassMatrixDiagonal(model, L).sum(), 3 * total, 1e-12 * total);
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(M).eigenvalues().minCoeff(), 0.0);
}

}  // namespace
}  // namespace cdpm
