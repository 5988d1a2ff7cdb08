#include "cdpm/design/modal_analysis.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "cdpm/design/inverse_kinematics.h"
#include "cdpm/design/linearization.h"
#include "model_test_util.h"

namespace cdpm {
namespace {

using testing::MatricesNear;

LinearModel GenericLinearModel(MassModel mass, int n = 6) {
  RobotDescription robot = testing::FiveCableRobot();
  robot.mass_model = mass;
  robot.elements_per_cable = n;
  const FeModel model(robot);
  return Linearize(model, SolveInverseKinematics(model, {3.1, -2.4, 0.7}, Eigen::Vector3d::Zero(),
                                                 IkMethod::kSag));
}

class ModesWithMass : public ::testing::TestWithParam<MassModel> {};

TEST_P(ModesWithMass, SolveTheGeneralisedEigenproblem) {
  const LinearModel lm = GenericLinearModel(GetParam());
  const Modes modes = ComputeModes(lm);
  const int ndof = lm.num_dofs();
  ASSERT_EQ(modes.frequencies_hz.size(), ndof);
  ASSERT_EQ(modes.shapes.cols(), ndof);
  // Ascending, positive (stable equilibrium), and the same as Eigen's generalised solver.
  for (int j = 1; j < ndof; ++j) EXPECT_LE(modes.frequencies_hz[j - 1], modes.frequencies_hz[j]);
  EXPECT_GT(modes.frequencies_hz[0], 0.0);
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> reference(lm.stiffness, lm.mass,
                                                                            Eigen::EigenvaluesOnly);
  const Eigen::VectorXd omega2 = (2 * M_PI * modes.frequencies_hz).array().square();
  EXPECT_TRUE(MatricesNear(omega2, reference.eigenvalues(), 1e-10));
  // K Φ = M Φ Ω², Φᵀ M Φ = I.
  const Eigen::MatrixXd& phi = modes.shapes;
  const Eigen::MatrixXd residual = lm.stiffness * phi - lm.mass * phi * omega2.asDiagonal();
  EXPECT_LT(residual.norm() / (lm.stiffness * phi).norm(), 1e-10);
  EXPECT_TRUE(MatricesNear(phi.transpose() * lm.mass * phi, Eigen::MatrixXd::Identity(ndof, ndof), 1e-10));
  // π by hand for every mode.
  for (int j = 0; j < ndof; ++j) {
    const Eigen::VectorXd e = lm.participation_weight.cwiseProduct(phi.col(j).cwiseAbs2());
    EXPECT_NEAR(modes.ee_participation[j], e.tail<3>().sum() / e.sum(), 1e-14);
    EXPECT_GE(modes.ee_participation[j], 0.0);
    EXPECT_LE(modes.ee_participation[j], 1.0);
  }
  // The EE modes exist: at least three modes with π > 0.2 (the EE's 3 translations).
  EXPECT_GE((modes.ee_participation.array() > 0.2).count(), 3);
}

INSTANTIATE_TEST_SUITE_P(MassModels, ModesWithMass,
                         ::testing::Values(MassModel::kLumped, MassModel::kConsistent));

// Consistent mass is a Rayleigh–Ritz discretisation (upper bounds of the continuum's frequencies
// for this stiffness), lumped mass lies below; both converge as O(n⁻²), so their gap shrinks ~4×
// when n doubles.
TEST(Modes, ConsistentAndLumpedMassBracketAndConverge) {
  Eigen::VectorXd gap[2];
  int which = 0;
  for (int n : {6, 12}) {
    const Modes lumped = ComputeModes(GenericLinearModel(MassModel::kLumped, n));
    const Modes consistent = ComputeModes(GenericLinearModel(MassModel::kConsistent, n));
    gap[which] = (consistent.frequencies_hz - lumped.frequencies_hz).head(3);
    EXPECT_GT(gap[which].minCoeff(), 0.0) << "n " << n;
    ++which;
  }
  for (int j = 0; j < 3; ++j) {
    EXPECT_GT(gap[0][j] / gap[1][j], 3.0) << j;
    EXPECT_LT(gap[0][j] / gap[1][j], 5.0) << j;
  }
}

}  // namespace
}  // namespace cdpm
