// The rigid-platform FE model (docs/model.md §9): forces against the potential energy, every
// derivative (K, B, C, D, the attachment Jacobian) against central differences on three
// irregular layouts, K's asymmetry law, and the mass matrices against the kinetic energy.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <memory>
#include <random>

#include "cdpm/design/cable_element.h"
#include "cdpm/design/fe_model.h"
#include "cdpm/design/platform_forces.h"
#include "cdpm/design/platform_linearization.h"
#include "cdpm/design/platform_model.h"
#include "cdpm/runtime/input_error.h"
#include "platform_test_util.h"

namespace cdpm {
namespace {

using testing::CentralDifferences;
using testing::MatricesNear;

// Elastic energy Σ EA (Lc − l)²/(2 l) plus the weights' potential: ρ l g z of every interior node,
// ρ l g/2 z of every attachment (the end nodes' share), m g z_G — written here from model.md §2, §9
// independently of platform_forces.cc.
double PotentialEnergy(const PlatformModel& model, const PlatformState& q, const Eigen::VectorXd& L) {
  const int n = model.elements_per_cable();
  const double g = model.gravity();
  double energy = model.platform_mass() * g * q.position.z();
  for (int i = 0; i < model.num_cables(); ++i) {
    const double l = L[i] / n, ea = model.axial_stiffness(i), rho = model.mass_per_length(i);
    for (int k = 1; k <= n; ++k) {
      const Eigen::Vector3d xa = model.NodePosition(q, i, k - 1), xb = model.NodePosition(q, i, k);
      const double stretch = std::max(0.0, (xb - xa).norm() - l);
      energy += 0.5 * ea * stretch * stretch / l;
      energy += rho * l * g * xb.z() * (k < n ? 1.0 : 0.5);
    }
  }
  return energy;
}

class PlatformOnLayout : public ::testing::TestWithParam<int> {
 protected:
  void SetUp() override {
    RobotDescription robot = testing::PlatformLayout(GetParam());
    robot.rayleigh_alpha = 0.02;
    robot.rayleigh_beta = 3e-4;
    model_ = std::make_unique<PlatformModel>(robot);
    testing::GenericPlatformConfiguration(*model_, {1.3, -0.8, 0.4}, {0.07, -0.05, 0.11},
                                          17u + GetParam(), &q_, &L_);
    // The derivatives hold at any configuration: linearise this generic (non-equilibrium) one.
    PlatformEquilibrium at;
    at.state = q_;
    at.L = L_;
    lm_ = LinearizePlatform(*model_, at);
  }
  Eigen::VectorXd ForcesAt(const Eigen::VectorXd& delta) const {
    Eigen::VectorXd F;
    ComputePlatformForces(*model_, model_->Retract(q_, delta), L_, &F);
    return F;
  }
  std::unique_ptr<PlatformModel> model_;
  PlatformState q_;
  Eigen::VectorXd L_;
  LinearModel lm_;
};

TEST_P(PlatformOnLayout, ForcesAndMomentsAreMinusTheEnergyGradient) {
  const Eigen::MatrixXd gradient = CentralDifferences(
      [&](const Eigen::VectorXd& delta) {
        return Eigen::VectorXd::Constant(1, PotentialEnergy(*model_, model_->Retract(q_, delta), L_));
      },
      Eigen::VectorXd::Zero(model_->num_dofs()));
  Eigen::VectorXd F;
  ComputePlatformForces(*model_, q_, L_, &F);
  EXPECT_TRUE(MatricesNear(F.transpose(), -gradient, 1e-7));
}

TEST_P(PlatformOnLayout, StiffnessMatchesDifferences) {
  const Eigen::MatrixXd fd =
      -CentralDifferences([&](const Eigen::VectorXd& d) { return ForcesAt(d); },
                          Eigen::VectorXd::Zero(model_->num_dofs()));
  EXPECT_TRUE(MatricesNear(lm_.stiffness, fd, 1e-7));
}

// model.md §9: K is symmetric except K_θθ − K_θθᵀ = [net moment]× (here far from equilibrium).
TEST_P(PlatformOnLayout, StiffnessAsymmetryIsTheNetMoment) {
  Eigen::VectorXd F;
  Eigen::MatrixXd K;
  ComputePlatformForces(*model_, q_, L_, &F, &K);
  const int T = model_->platform_dof() + 3;
  Eigen::MatrixXd expected = Eigen::MatrixXd::Zero(K.rows(), K.cols());
  expected.block<3, 3>(T, T) = CrossMatrix(F.segment<3>(T));
  ASSERT_GT(F.segment<3>(T).norm(), 1.0) << "the generic configuration must carry a net moment";
  EXPECT_TRUE(MatricesNear(K - K.transpose(), expected, 1e-10, K.norm()));
}

TEST_P(PlatformOnLayout, InputMatchesDifferences) {
  const Eigen::MatrixXd fd = CentralDifferences(
      [&](const Eigen::VectorXd& L) {
        Eigen::VectorXd F;
        ComputePlatformForces(*model_, q_, L, &F);
        return F;
      },
      L_);
  EXPECT_TRUE(MatricesNear(lm_.input, fd, 1e-7));
}

TEST_P(PlatformOnLayout, OutputAndFeedthroughMatchDifferences) {
  const Eigen::MatrixXd C = CentralDifferences(
      [&](const Eigen::VectorXd& d) { return PlatformEeEndTensions(*model_, model_->Retract(q_, d), L_); },
      Eigen::VectorXd::Zero(model_->num_dofs()));
  EXPECT_TRUE(MatricesNear(lm_.output, C, 1e-7));
  const Eigen::MatrixXd D = CentralDifferences(
      [&](const Eigen::VectorXd& L) { return PlatformEeEndTensions(*model_, q_, L); }, L_);
  EXPECT_TRUE(MatricesNear(Eigen::MatrixXd(lm_.feedthrough.asDiagonal()), D, 1e-7));
}

TEST_P(PlatformOnLayout, DampingIsRayleigh) {
  EXPECT_TRUE(MatricesNear(lm_.damping, 0.02 * lm_.mass + 3e-4 * lm_.stiffness, 1e-15));
}

// ∂a_i/∂[Δp; Δθ] = [I₃, −[r_i]×] (model.md §9) against differences of the attachment positions;
// the platform's lumped mass block against Σ μ_i J_iᵀ J_i + blkdiag(m I₃, R I_G Rᵀ) built from them.
TEST_P(PlatformOnLayout, AttachmentJacobianAndLumpedPlatformMass) {
  const PlatformModel& model = *model_;
  const int P = model.platform_dof(), n = model.elements_per_cable();
  const Eigen::VectorXd mu = EndNodeMasses(model, L_);
  Eigen::MatrixXd expected = Eigen::MatrixXd::Zero(6, 6);
  expected.topLeftCorner<3, 3>() = model.platform_mass() * Eigen::Matrix3d::Identity();
  expected.bottomRightCorner<3, 3>() = q_.rotation * model.platform().inertia * q_.rotation.transpose();
  for (int i = 0; i < model.num_cables(); ++i) {
    const Eigen::MatrixXd J = CentralDifferences(
        [&](const Eigen::VectorXd& d6) {
          Eigen::VectorXd d = Eigen::VectorXd::Zero(model.num_dofs());
          d.tail<6>() = d6;
          return Eigen::VectorXd(model.NodePosition(model.Retract(q_, d), i, n));
        },
        Eigen::VectorXd::Zero(6));
    Eigen::MatrixXd analytic(3, 6);
    analytic << Eigen::Matrix3d::Identity(), -CrossMatrix(model.Lever(q_, i));
    EXPECT_TRUE(MatricesNear(analytic, J, 1e-8)) << "cable " << i;
    EXPECT_NEAR(mu[i], 0.5 * model.mass_per_length(i) * L_[i] / n, 1e-15);
    expected += mu[i] * J.transpose() * J;
  }
  EXPECT_TRUE(MatricesNear(PlatformLumpedMass(model, q_, L_), expected, 1e-8));
  EXPECT_TRUE(MatricesNear(lm_.ee_weight, expected, 1e-8));
  if (model.robot().mass_model == MassModel::kLumped) {
    EXPECT_TRUE(MatricesNear(lm_.mass.block(P, P, 6, 6), expected, 1e-8));
  }
}

// δ̇ᵀ M δ̇ = Σ_elements (ρ l/3)(|v_a|² + v_a·v_b + |v_b|²) + m |v_G|² + ωᵀ I ω for the
// consistent model (linear velocity along each element), the lumped one with (ρ l/2) at each end.
TEST_P(PlatformOnLayout, MassMatrixIsTheKineticEnergy) {
  const PlatformModel& model = *model_;
  const int n = model.elements_per_cable(), P = model.platform_dof();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd rate(model.num_dofs());
  for (int j = 0; j < rate.size(); ++j) rate[j] = u(rng);
  auto velocity = [&](int cable, int node) -> Eigen::Vector3d {
    if (node == 0) return Eigen::Vector3d::Zero();
    if (node == n) return rate.segment<3>(P) + rate.segment<3>(P + 3).cross(model.Lever(q_, cable));
    return rate.segment<3>(model.NodeDof(cable, node));
  };
  const bool consistent = model.robot().mass_model == MassModel::kConsistent;
  const Eigen::Vector3d w = rate.segment<3>(P + 3);
  double energy = model.platform_mass() * rate.segment<3>(P).squaredNorm() +
                  w.dot(model.WorldInertia(q_.rotation) * w);
  for (int i = 0; i < model.num_cables(); ++i) {
    const double m = model.mass_per_length(i) * L_[i] / n;
    for (int k = 1; k <= n; ++k) {
      const Eigen::Vector3d va = velocity(i, k - 1), vb = velocity(i, k);
      energy += consistent ? m / 3 * (va.squaredNorm() + va.dot(vb) + vb.squaredNorm())
                           : m / 2 * (va.squaredNorm() + vb.squaredNorm());
    }
  }
  const Eigen::MatrixXd M = PlatformMassMatrix(model, q_, L_);
  EXPECT_NEAR(rate.dot(M * rate), energy, 1e-12 * energy);
  EXPECT_TRUE(MatricesNear(M, M.transpose(), 1e-15));
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(M).eigenvalues().minCoeff(), 0.0);
}

INSTANTIATE_TEST_SUITE_P(ThreeIrregularLayouts, PlatformOnLayout, ::testing::Values(0, 1, 2));

TEST(PlatformModel, RefusesAPointMassRobotAndFeModelRefusesAPlatform) {
  EXPECT_THROW(PlatformModel{PaperRobot()}, InputError);
  try {
    FeModel model(testing::PlatformLayout(0));
    FAIL() << "FeModel accepted a platform";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "robot.platform: rigid platforms are not supported here in this version (point-mass robots only)");
  }
}

TEST(PlatformModel, DofLayoutAndRetraction) {
  const PlatformModel model(testing::PlatformLayout(2));
  EXPECT_EQ(model.num_dofs(), 3 * 8 * 3 + 6);
  EXPECT_EQ(model.platform_dof(), 72);
  EXPECT_EQ(model.NodeDof(0, 0), -1);
  EXPECT_EQ(model.NodeDof(0, 4), -1);
  EXPECT_EQ(model.NodeDof(7, 3), 69);
  const Eigen::Matrix3d R = RotationFromVector({0.3, -0.2, 0.5});
  PlatformState q = model.StraightState({0.5, 0.2, 0.1}, R);
  Eigen::VectorXd d = Eigen::VectorXd::Zero(model.num_dofs());
  d.tail<3>() << 0.0, 0.0, 0.25;
  const PlatformState r = model.Retract(q, d);
  // R stays on SO(3) and turned by 0.25 rad about the world z axis.
  EXPECT_NEAR((r.rotation * r.rotation.transpose() - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-15);
  EXPECT_NEAR(RotationVector(r.rotation * R.transpose()).z(), 0.25, 1e-15);
  EXPECT_NEAR((RotationVector(RotationFromVector({0.3, -0.2, 0.5})) - Eigen::Vector3d(0.3, -0.2, 0.5)).norm(), 0.0, 1e-15);
}

}  // namespace
}  // namespace cdpm
