// The sag-compensated IK of a rigid platform (docs/model.md §9, platform_sag_ik.h): the KKT
// system's Jacobian by finite differences, the pose reached by the FE statics of the returned
// lengths, the criterion recomputed by the wrench tension distribution, the taut branch, the
// inertial terms, the point-mass limit against the version-1 sag IK, and the errors.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "cdpm/design/cable_chain.h"
#include "cdpm/design/fe_model.h"
#include "cdpm/design/inverse_kinematics.h"
#include "cdpm/design/platform_forces.h"
#include "cdpm/design/platform_sag_ik.h"
#include "cdpm/design/platform_statics.h"
#include "cdpm/design/wrench_tension_distribution.h"
#include "cdpm/runtime/input_error.h"
#include "platform_test_util.h"

namespace cdpm {
namespace {

using testing::MatricesNear;

double MomentScale(const PlatformModel& model) {
  double rho = 0.0;
  for (const auto& b : model.platform().attachments) rho = std::max(rho, b.norm());
  return rho > 0 ? rho : 1.0;
}

Eigen::Vector3d TestPosition(int layout) { return {0.8, -0.5, layout == 2 ? 0.2 : -1.0}; }

class PlatformSagIkOnLayout : public ::testing::TestWithParam<int> {};

// ∂R/∂[L; λ] against central differences, with one cable held at its lower bound, one at its
// upper, at the full weight and at a reduced one, with inertial terms.
TEST_P(PlatformSagIkOnLayout, KktJacobianMatchesFiniteDifferences) {
  const PlatformModel model(testing::PlatformLayout(GetParam()));
  const int N = model.num_cables();
  const Eigen::Vector3d p = TestPosition(GetParam());
  const Eigen::Matrix3d R = RotationFromVector({0.03, -0.02, 0.1}) * RotationFromVector(model.platform().orientation);
  PlatformMotion motion;
  motion.acceleration = {0.3, -0.2, 0.5};
  motion.angular_velocity = {0.1, 0.2, -0.1};
  motion.angular_acceleration = {0.2, 0.1, 0.3};
  const PlatformIkResult massless = SolvePlatformMasslessIk(model, p, R, motion);
  for (double s : {1.0, 0.6}) {
    PlatformSagKktInput in;
    in.L = 0.9995 * massless.equilibrium.L;
    in.lambda.resize(6);
    in.lambda << 40.0, -25.0, 180.0, 12.0, -7.0, 3.0;
    in.active = Eigen::VectorXi::Zero(N);
    in.active[0] = -1;
    in.active[N - 1] = 1;
    in.lo = Eigen::VectorXd::Constant(N, 10.0);
    in.hi = Eigen::VectorXd::Constant(N, 900.0);
    in.weight_scale = s;
    Eigen::VectorXd r;
    Eigen::MatrixXd J;
    ASSERT_TRUE(PlatformSagKktResidual(model, p, R, motion, in, &r, &J));
    // Central differences with the step 1e-6·L: near T_min a chain's tension is so curved in L
    // (its sag) that the default step cbrt(eps)·L leaves an O(h²) error of 2e-6 (measured: 1.9e-6
    // at h = 1e-4 m, 1.9e-8 at 1e-5 m); round-off (1e-9 N over 1e-5 m) stays below 1e-9.
    Eigen::MatrixXd fd = Eigen::MatrixXd::Constant(N + 6, N + 6, std::nan(""));
    for (int j = 0; j < N + 6; ++j) {
      const double h = j < N ? 1e-6 * in.L[j] : 1e-3;
      PlatformSagKktInput plus = in, minus = in;
      (j < N ? plus.L[j] : plus.lambda[j - N]) += h;
      (j < N ? minus.L[j] : minus.lambda[j - N]) -= h;
      Eigen::VectorXd rp, rm;
      ASSERT_TRUE(PlatformSagKktResidual(model, p, R, motion, plus, &rp));
      ASSERT_TRUE(PlatformSagKktResidual(model, p, R, motion, minus, &rm));
      fd.col(j) = (rp - rm) / (2 * h);
    }
    // Measured agreement 1.2e-8 .. 5.5e-8; the end masses' weight term alone is 2e-6 of J.
    EXPECT_TRUE(MatricesNear(J, fd, 4e-7)) << "weight scale " << s;
  }
}

// The returned lengths, solved again by the FE statics from another pose (1.9 mm and 1.2 mrad
// away: from 1 cm the statics' Newton fails on layout 1, n = 2, a limit of
// SolvePlatformEquilibrium's cold start, not of these lengths), put G at p within
// 1e-9 m and R within 1e-9 rad; their EE-end tensions are the criterion's for the last elements'
// directions of that equilibrium (recomputed by the wrench tension distribution, an active-set QP
// solver independent of the IK's Newton); every cable is on its taut branch.
TEST_P(PlatformSagIkOnLayout, LengthsPutThePlatformAtThePoseWithTheCriterionsTensions) {
  const PlatformModel model(testing::PlatformLayout(GetParam()));
  const int N = model.num_cables(), n = model.elements_per_cable();
  const double g = model.gravity();
  for (const Eigen::Vector3d& turn : {Eigen::Vector3d(0.0, 0.0, 0.0), Eigen::Vector3d(0.1, -0.05, 0.2)}) {
    const Eigen::Vector3d p = TestPosition(GetParam());
    const Eigen::Matrix3d R = RotationFromVector(turn) * RotationFromVector(model.platform().orientation);
    const PlatformIkResult ik = SolvePlatformSagIk(model, p, R);
    EXPECT_EQ(ik.certificate.method, "sag-kkt-newton");
    EXPECT_LE(ik.certificate.position_error_m, 1e-9);
    EXPECT_LE(ik.certificate.rotation_error_rad, 1e-9);
    EXPECT_LE(ik.certificate.kkt_residual_rel, 1e-8);
    const Eigen::VectorXd& L = ik.equilibrium.L;

    const PlatformState elsewhere =
        model.StraightState(p + Eigen::Vector3d(1e-3, -7e-4, 1.5e-3), RotationFromVector({4e-4, 6e-4, -1e-3}) * R);
    const PlatformEquilibrium eq = SolvePlatformEquilibrium(model, L, elsewhere);
    EXPECT_LE((eq.state.position - p).norm(), 1e-9) << "turn " << turn.transpose();
    EXPECT_LE(RotationVector(R.transpose() * eq.state.rotation).norm(), 1e-9);

    const double rho = MomentScale(model);
    Eigen::MatrixXd W(6, N);
    Eigen::VectorXd w = Eigen::VectorXd::Zero(6);
    w[2] = model.platform_mass() * g;
    for (int i = 0; i < N; ++i) {
      const Eigen::Vector3d a = model.NodePosition(eq.state, i, n), r = a - eq.state.position;
      const Eigen::Vector3d u = (model.NodePosition(eq.state, i, n - 1) - a).normalized();
      W.col(i) << u, r.cross(u) / rho;
      const Eigen::Vector3d end_weight(0.0, 0.0, -0.5 * model.mass_per_length(i) * L[i] / n * g);
      w.head<3>() -= end_weight;
      w.tail<3>() -= r.cross(end_weight) / rho;
      // Taut branch: the last element rises from the attachment towards the anchor (above it), and
      // a longer cable pulls less (its own chain, solved again with the attachment held).
      if (model.anchor(i).z() > a.z()) {
        EXPECT_GT(u.z(), 0.0) << "cable " << i;
      }
      const CableSpec spec{model.axial_stiffness(i), model.mass_per_length(i), n, g};
      const double h = 1e-6 * L[i];
      EXPECT_LT(SolveCableChain(model.anchor(i), a, L[i] + h, spec).tension_ee_end(),
                SolveCableChain(model.anchor(i), a, L[i] - h, spec).tension_ee_end()) << "cable " << i;
    }
    const WrenchTensionDistribution td =
        DistributeWrenchTensions(W, w, Eigen::VectorXd::Constant(N, model.robot().tension_min),
                                 Eigen::VectorXd::Constant(N, model.robot().tension_max));
    ASSERT_EQ(td.status, TensionStatus::kOptimal) << td.message;
    EXPECT_TRUE(MatricesNear(eq.tension_ee_end, td.tensions, 1e-8));
    // Sag matters here: the massless lengths leave the platform off the pose.
    const PlatformIkResult massless = SolvePlatformMasslessIk(model, p, R);
    EXPECT_GT(massless.certificate.position_error_m, 1e-5);
  }
}

// With the d'Alembert wrench of a moving platform the FE equilibrium is at the pose too.
TEST_P(PlatformSagIkOnLayout, InertialTermsAreBalancedAtThePose) {
  const PlatformModel model(testing::PlatformLayout(GetParam()));
  const Eigen::Vector3d p = TestPosition(GetParam());
  const Eigen::Matrix3d R = RotationFromVector(model.platform().orientation);
  PlatformMotion motion;
  motion.acceleration = {0.4, -0.3, 0.6};
  motion.angular_velocity = {0.2, -0.1, 0.5};
  motion.angular_acceleration = {-0.3, 0.4, 0.8};
  const PlatformIkResult ik = SolvePlatformSagIk(model, p, R, motion);
  EXPECT_LE(ik.certificate.position_error_m, 1e-9);
  EXPECT_LE(ik.certificate.rotation_error_rad, 1e-9);
  const PlatformWrench inertial = PlatformInertialWrench(model, R, motion);
  Eigen::VectorXd F;
  ComputePlatformForces(model, ik.equilibrium.state, ik.equilibrium.L, &F, nullptr, inertial);
  EXPECT_LE(PlatformResidual(model, F), ik.equilibrium.tolerance);
  const PlatformIkResult at_rest = SolvePlatformSagIk(model, p, R);
  EXPECT_GT((ik.equilibrium.L - at_rest.equilibrium.L).cwiseAbs().maxCoeff(), 1e-5);
  // A warm start from the resting solution reaches the same lengths.
  const PlatformIkResult warm = SolvePlatformSagIk(model, p, R, motion, &at_rest.equilibrium);
  EXPECT_LE((warm.equilibrium.L - ik.equilibrium.L).cwiseAbs().maxCoeff(), 1e-9);
}

INSTANTIATE_TEST_SUITE_P(ThreeIrregularLayouts, PlatformSagIkOnLayout, ::testing::Values(0, 1, 2));

// Every attachment at G (b_i = 0, allowed in code) and a tiny inertia: the version-1 sag IK's
// lengths and tensions, at points where its criterion's bounds are free and where one is active.
TEST(PlatformSagIk, PointMassLimitReproducesTheVersionOneSagIk) {
  RobotDescription v1 = PaperRobot();
  const FeModel point(v1);
  const PlatformModel model(testing::PointMassLimit(v1));
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(3, -2, -1), Eigen::Vector3d(-8, 6, 2)}) {
    const IkResult one = SolveInverseKinematicsCertified(point, p, Eigen::Vector3d::Zero(), IkMethod::kSag);
    ASSERT_TRUE(one.certificate.taut_branch_infeasible.empty()) << p.transpose();
    const PlatformIkResult two = SolvePlatformSagIk(model, p, Eigen::Matrix3d::Identity());
    EXPECT_LE(two.certificate.position_error_m, 1e-9);
    EXPECT_LE((two.equilibrium.L - one.equilibrium.L).cwiseAbs().maxCoeff(), 1e-9) << p.transpose();
    EXPECT_TRUE(MatricesNear(two.equilibrium.tension_ee_end, one.equilibrium.tension_ee_end, 1e-9));
  }
}

// (A pose outside the wrench-feasible workspace: PlatformMasslessIk's test in
// platform_statics_test.cc runs both IKs.) A cable whose own weight needs more than T_max on its
// taut branch names the cable and T_max.
TEST(PlatformSagIk, ACableTooHeavyForTMaxIsAnErrorNamingThePoseAndTheBound) {
  RobotDescription heavy = testing::PlatformLayout(0);
  heavy.tension_max = 60.0;
  for (auto& c : heavy.cables) c.mass_per_length = 2.0;
  try {
    SolvePlatformSagIk(PlatformModel(heavy), {0.3, 0.2, 4.0}, RotationFromVector(heavy.platform->orientation));
    FAIL() << "accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("is unreachable: outside the wrench-feasible workspace: "), std::string::npos) << what;
    EXPECT_NE(what.find("T_max = 60 N"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace cdpm
