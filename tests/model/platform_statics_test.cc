// Statics of a rigid platform (docs/model.md §9): the structure matrix, the wrench tension
// distribution, the massless IK for a pose, the FE equilibrium, and its errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <string>

#include "cdpm/design/platform_forces.h"
#include "cdpm/design/platform_linearization.h"
#include "cdpm/design/platform_sag_ik.h"
#include "cdpm/design/platform_statics.h"
#include "cdpm/design/tension_distribution.h"
#include "cdpm/design/wrench_tension_distribution.h"
#include "cdpm/runtime/input_error.h"
#include "platform_test_util.h"

namespace cdpm {
namespace {

using testing::MatricesNear;

// With massless single-element cables the platform's generalised force is W T + the weight
// (model.md §9): W is the wrench of unit tensions.
TEST(PlatformStructureMatrix, IsTheWrenchOfUnitTensions) {
  RobotDescription robot = testing::PlatformLayout(0);
  robot.elements_per_cable = 1;
  for (auto& c : robot.cables) c.mass_per_length = 0.0;
  const PlatformModel model(robot);
  const Eigen::Vector3d p(0.7, -1.1, 0.3);
  const Eigen::Matrix3d R = RotationFromVector({0.1, 0.2, -0.3});
  const PlatformState q = model.StraightState(p, R);
  Eigen::VectorXd L(6);
  for (int i = 0; i < 6; ++i) L[i] = 0.998 * (model.anchor(i) - model.NodePosition(q, i, 1)).norm();
  Eigen::VectorXd F;
  ComputePlatformForces(model, q, L, &F);
  const Eigen::VectorXd T = PlatformEeEndTensions(model, q, L);
  Eigen::VectorXd expected = PlatformStructureMatrix(model, p, R) * T;
  expected[2] -= model.platform_mass() * model.gravity();
  EXPECT_TRUE(MatricesNear(F, expected, 1e-14));
  EXPECT_EQ(PlatformStructureRank(model, PlatformStructureMatrix(model, p, R)), 6);
}

// The generic-dimension distribution agrees with the point mass's (an independent implementation)
// on random 3-D problems, bounds active or not.
TEST(WrenchTensionDistribution, AgreesWithThePointMassDistributionInThreeDimensions) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int with_active = 0;
  int feasible = 0;
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::Matrix3Xd W(3, 6);
    for (int i = 0; i < 6; ++i) {
      W.col(i) = Eigen::Vector3d(u(rng), u(rng), 1.0 + 0.5 * u(rng)).normalized();
    }
    const Eigen::Vector3d w(100 * u(rng), 100 * u(rng), 500 + 200 * u(rng));
    const double lo = 30.0, hi = 160.0;
    const TensionDistribution a = DistributeTensions(W, w, lo, hi);
    const WrenchTensionDistribution b =
        DistributeWrenchTensions(Eigen::MatrixXd(W), Eigen::VectorXd(w),
                                 Eigen::VectorXd::Constant(6, lo), Eigen::VectorXd::Constant(6, hi));
    ASSERT_EQ(a.status, b.status) << trial;
    if (a.status != TensionStatus::kOptimal) continue;
    ++feasible;
    with_active += a.active.cwiseAbs().sum() > 0 ? 1 : 0;
    EXPECT_TRUE(MatricesNear(b.tensions, a.tensions, 1e-10)) << trial;
    EXPECT_EQ(b.active, a.active) << trial;
  }
  // The sample must exercise both cases.
  EXPECT_GT(with_active, 5) << feasible << " feasible";
  EXPECT_GT(feasible - with_active, 5) << feasible << " feasible";
}

class PlatformIkOnLayout : public ::testing::TestWithParam<int> {};

// Massless IK: the criterion's KKT conditions hold, the FE equilibrium under its lengths balances
// to the scaled tolerance, is symmetric there, and sits near the pose (the cables' sag only).
TEST_P(PlatformIkOnLayout, MasslessIkGivesACertifiedEquilibriumNearThePose) {
  const PlatformModel model(testing::PlatformLayout(GetParam()));
  const Eigen::Vector3d p(0.8, -0.5, GetParam() == 2 ? 0.2 : -1.0);
  const Eigen::Matrix3d R = RotationFromVector(model.platform().orientation);
  const PlatformIkResult ik = SolvePlatformMasslessIk(model, p, R);
  const PlatformEquilibrium& eq = ik.equilibrium;
  EXPECT_LE(ik.certificate.kkt_residual_rel, 1e-12);
  for (int i = 0; i < model.num_cables(); ++i) {
    EXPECT_TRUE(TensionWithinLimits(ik.certificate.ik_tensions[i], model.robot().tension_min,
                                    model.robot().tension_max));
    EXPECT_NEAR(ik.certificate.length_to_chord[i],
                1.0 / (1.0 + ik.certificate.ik_tensions[i] / model.axial_stiffness(i)), 1e-15);
  }
  Eigen::VectorXd F;
  ComputePlatformForces(model, eq.state, eq.L, &F);
  EXPECT_LE(PlatformResidual(model, F), eq.tolerance);
  EXPECT_LE(eq.tolerance, 1e-8);
  // Sag moves the platform by centimetres at most, and turns it by milliradians.
  EXPECT_LT(ik.certificate.position_error_m, 0.05);
  EXPECT_GT(ik.certificate.position_error_m, 1e-5);
  EXPECT_LT(ik.certificate.rotation_error_rad, 0.05);
  const LinearModel lm = LinearizePlatform(model, eq);
  EXPECT_TRUE(MatricesNear(lm.stiffness, lm.stiffness.transpose(), 1e-10));
}

INSTANTIATE_TEST_SUITE_P(ThreeIrregularLayouts, PlatformIkOnLayout, ::testing::Values(0, 1, 2));

// With light cables (ρ → 0) the FE equilibrium under the massless lengths is at the pose and its
// EE-end tensions are the criterion's.
TEST(PlatformMasslessIk, IsExactForLightCables) {
  RobotDescription robot = testing::PlatformLayout(0);
  for (auto& c : robot.cables) c.mass_per_length = 1e-6;
  const PlatformModel model(robot);
  const Eigen::Vector3d p(0.4, 0.3, -0.5);
  const Eigen::Matrix3d R = RotationFromVector({0.02, 0.05, 0.3});
  const PlatformIkResult ik = SolvePlatformMasslessIk(model, p, R);
  EXPECT_LT(ik.certificate.position_error_m, 1e-6);
  EXPECT_LT(ik.certificate.rotation_error_rad, 1e-6);
  EXPECT_TRUE(MatricesNear(ik.equilibrium.tension_ee_end, ik.certificate.ik_tensions, 1e-6));
}

// Both IKs for poses, massless and sag-compensated (platform_sag_ik.h).
TEST(PlatformMasslessIk, APoseOutsideTheWorkspaceIsAnErrorNamingThePoseAndTheBound) {
  const PlatformModel model(testing::PlatformLayout(0));
  for (bool sag : {false, true}) {
    try {
      if (sag) {
        SolvePlatformSagIk(model, {0.0, 0.0, 9.0}, Eigen::Matrix3d::Identity());
      } else {
        SolvePlatformMasslessIk(model, {0.0, 0.0, 9.0}, Eigen::Matrix3d::Identity());
      }
      ADD_FAILURE() << "accepted, sag " << sag;
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind("inverse kinematics: pose p = (0, 0, 9) m, rotation vector (0, 0, 0) rad "
                           "is unreachable: outside the wrench-feasible workspace: ", 0), 0u) << what;
      EXPECT_NE(what.find("T_m"), std::string::npos) << what;
    }
  }
}

// Layout 2 from its generic configuration: Newton's first steps slacken elements, whose interior
// nodes then carry their weight with no stiffness (the tangent is singular), and the solver used
// to stop there; it now re-shapes the cables at the current pose and goes on. From 36 offsets of
// 1 mm to 3 cm and 1 to 30 mrad around the solution (the simulation starts near its pose) it
// converges on layouts 0 and 2, always to the same equilibrium. (Layout 1 at this pose still stops:
// the line search finds no decrease at 62 N after the re-shapes.)
TEST(PlatformEquilibrium, ConvergesFromGenericStartsAndOffsetsToOneEquilibrium) {
  for (int layout : {0, 2}) {
    const PlatformModel model(testing::PlatformLayout(layout));
    PlatformState q;
    Eigen::VectorXd L;
    testing::GenericPlatformConfiguration(model, {0.3, -0.4, 2.0}, {0.05, -0.02, 0.08}, 7u, &q, &L);
    const PlatformEquilibrium eq = SolvePlatformEquilibrium(model, L, q);
    EXPECT_LE(eq.residual, eq.tolerance) << "layout " << layout;
    EXPECT_GT(PlatformEeEndTensions(model, eq.state, L).minCoeff(), 0.0);
    double worst = 0.0;
    for (double d : {0.001, 0.01, 0.03}) {
      for (int axis = 0; axis < 6; ++axis) {
        for (int sign : {-1, 1}) {
          PlatformState start = eq.state;
          if (axis < 3) start.position[axis] += sign * d;
          else start.rotation = RotationFromVector(sign * d * Eigen::Vector3d::Unit(axis - 3)) * start.rotation;
          const PlatformEquilibrium again = SolvePlatformEquilibrium(model, L, start);
          EXPECT_LE(again.residual, again.tolerance);
          worst = std::max({worst, (again.state.position - eq.state.position).norm(),
                            RotationVector(again.state.rotation * eq.state.rotation.transpose()).norm()});
        }
      }
    }
    // The same equilibrium to what the residual tolerance allows.
    EXPECT_LT(worst, 1e-9) << "layout " << layout;
  }
}

TEST(PlatformEquilibrium, ASlackCableIsAnErrorNamingIt) {
  RobotDescription robot = testing::PlatformLayout(0);
  robot.elements_per_cable = 1;
  for (auto& c : robot.cables) c.mass_per_length = 0.0;
  const PlatformModel model(robot);
  const Eigen::Matrix3d R = RotationFromVector(model.platform().orientation);
  const PlatformIkResult ik = SolvePlatformMasslessIk(model, {0.0, 0.0, -1.0}, R);
  Eigen::VectorXd L = ik.equilibrium.L;
  L[3] *= 1.3;  // a massless cable far longer than its chord: slack
  try {
    SolvePlatformEquilibrium(model, L, ik.equilibrium.state);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("static equilibrium (platform)"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace cdpm
