#include "cdpm/design/inverse_kinematics.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>

#include "cdpm/design/cable_chain.h"
#include "cdpm/design/cable_element.h"
#include "cdpm/design/fe_forces.h"
#include "cdpm/design/tension_distribution.h"
#include "cdpm/runtime/input_error.h"
#include "model_test_util.h"

namespace cdpm {
namespace {

using testing::MatricesNear;

// An independent solver of min ½|T|² s.t. W T = w, lo <= T <= hi: ADMM (Boyd et al., 2011,
// "Distributed Optimization and Statistical Learning via ADMM", §5) with the splitting T = z,
// z in the box. Slow (linear convergence) but simple and unrelated to the active-set method.
Eigen::VectorXd AdmmTensions(const Eigen::Matrix3Xd& W, const Eigen::Vector3d& w, double lo, double hi) {
  const int N = static_cast<int>(W.cols());
  const Eigen::Matrix3d normal = W * W.transpose();
  const Eigen::Matrix3d normal_inverse = normal.inverse();
  auto project_affine = [&](const Eigen::VectorXd& v) -> Eigen::VectorXd {
    return v - W.transpose() * (normal_inverse * (W * v - w));
  };
  const double rho = 1.0;
  Eigen::VectorXd z = Eigen::VectorXd::Constant(N, 0.5 * (lo + hi)), u = Eigen::VectorXd::Zero(N), T;
  for (int it = 0; it < 200000; ++it) {
    T = project_affine(rho / (1 + rho) * (z - u));
    const Eigen::VectorXd z_old = z;
    z = (T + u).cwiseMax(lo).cwiseMin(hi);
    u += T - z;
    if ((T - z).norm() < 1e-11 && (z - z_old).norm() < 1e-11) break;
  }
  return z;
}

TEST(TensionDistribution, MatchesAnIndependentSolverWithActiveBounds) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int cases_with_active_bounds = 0, optimal_cases = 0, infeasible_cases = 0;
  for (int trial = 0; trial < 80; ++trial) {
    const int N = 4 + trial % 4;  // 4..7 cables around the EE, like anchors
    Eigen::Matrix3Xd W(3, N);
    for (int i = 0; i < N; ++i) {
      const double azimuth = 2 * M_PI * (i + 0.3 * u(rng)) / N, elevation = 0.5 + 0.3 * u(rng);
      W.col(i) = Eigen::Vector3d(std::cos(azimuth) * std::cos(elevation),
                                 std::sin(azimuth) * std::cos(elevation), std::sin(elevation));
    }
    const Eigen::Vector3d w(60 * u(rng), 60 * u(rng), 200.0);
    const double lo = 10.0 + 40.0 * std::abs(u(rng)), hi = 150.0 + 100 * std::abs(u(rng));
    const TensionDistribution d = DistributeTensions(W, w, lo, hi);
    if (d.status != TensionStatus::kOptimal) {
      // Independently infeasible: the ADMM iterate in the box cannot meet W T = w.
      ++infeasible_cases;
      EXPECT_GT((W * AdmmTensions(W, w, lo, hi) - w).norm(), 1e-3) << "trial " << trial;
      continue;
    }
    ++optimal_cases;
    if ((d.active.array() != 0).any()) ++cases_with_active_bounds;
    EXPECT_TRUE(MatricesNear(W * d.tensions, w, 1e-12)) << "trial " << trial;
    EXPECT_GE(d.tensions.minCoeff(), lo);
    EXPECT_LE(d.tensions.maxCoeff(), hi);
    EXPECT_TRUE(MatricesNear(d.tensions, AdmmTensions(W, w, lo, hi), 1e-8)) << "trial " << trial;
  }
  // The test must exercise the active bounds, not only the unconstrained solution.
  EXPECT_GE(optimal_cases, 40);
  EXPECT_GE(cases_with_active_bounds, 15);
  std::printf("tension QP: %d optimal (%d with active bounds), %d infeasible\n", optimal_cases,
              cases_with_active_bounds, infeasible_cases);
}

TEST(TensionDistribution, InfeasibleNamesTheCableAndTheLimit) {
  // Three cables: W T = w has the single solution T = W⁻¹w; cable 2 would need to push.
  Eigen::Matrix3Xd W(3, 3);
  W.col(0) = Eigen::Vector3d(1, 0, 1).normalized();
  W.col(1) = Eigen::Vector3d(-1, 0.2, 1).normalized();
  W.col(2) = Eigen::Vector3d(0, 1, 1).normalized();
  const TensionDistribution d = DistributeTensions(W, Eigen::Vector3d(0, -50, 100), 10, 2000);
  EXPECT_EQ(d.status, TensionStatus::kInfeasible);
  EXPECT_NE(d.message.find("cable 2"), std::string::npos) << d.message;
  EXPECT_NE(d.message.find("below its T_min"), std::string::npos) << d.message;
}

// The seed's massless method (model.md §3): W T = m(a − g⃗), L_i = |A_i − p|/(1 + T_i/EA).
TEST(InverseKinematics, MasslessLengthsFollowTheSeedFormula) {
  const FeModel model(testing::FiveCableRobot());
  const Eigen::Vector3d p(3.1, -2.4, 0.7), a(0.4, -0.3, 0.6);
  const Equilibrium eq = SolveInverseKinematics(model, p, a, IkMethod::kMassless);
  Eigen::Matrix3Xd W(3, 5);
  for (int i = 0; i < 5; ++i) W.col(i) = (model.anchor(i) - p).normalized();
  const double m = model.robot().ee_mass;
  const Eigen::Vector3d load = m * (a + Eigen::Vector3d(0, 0, model.gravity()));
  const TensionDistribution d = DistributeTensions(W, load, model.robot().tension_min, model.robot().tension_max);
  ASSERT_EQ(d.status, TensionStatus::kOptimal);
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(eq.L[i], (model.anchor(i) - p).norm() / (1 + d.tensions[i] / model.axial_stiffness(i)), 1e-12);
  }
  EXPECT_TRUE(MatricesNear(eq.ee_force, -m * a, 1e-15));
  // With heavy cables the EE is NOT at p (model.md §3), but close (centimetres).
  const double offset = (eq.ee_position() - p).norm();
  EXPECT_GT(offset, 1e-3);
  EXPECT_LT(offset, 0.1);
}

// Sag-compensated: the FE equilibrium under the lengths found puts the EE at p to 1e-9 m, for
// N = 3, 4, 5, with and without acceleration; the EE-end tensions are the minimum-norm
// distribution for the directions of the last elements, with the EE node's share of the cable
// weight in the load (the fixed point of inverse_kinematics.h).
TEST(InverseKinematics, SagCompensatedPutsTheEeAtP) {
  const Eigen::Vector3d points[] = {{3.1, -2.4, 0.7}, {-1.5, 2.0, -2.0}, {0.0, 0.0, 0.0}};
  for (RobotDescription robot : {PaperRobot(), testing::ThreeCableRobot(), testing::FiveCableRobot()}) {
    for (int n : {3, 12}) {
      robot.elements_per_cable = n;
      const FeModel model(robot);
      for (const Eigen::Vector3d& p : points) {
        for (const Eigen::Vector3d& a : {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.5, -0.4, 0.8)}) {
          const Equilibrium eq = SolveInverseKinematics(model, p, a, IkMethod::kSag);
          EXPECT_LT((eq.ee_position() - p).norm(), 1e-9) << robot.name << " n " << n << " p " << p.transpose();
          EXPECT_LT(eq.residual, 1e-7);
          // The fixed point: minimum-norm tensions for the final last-element directions.
          const int N = model.num_cables();
          Eigen::Matrix3Xd W(3, N);
          for (int i = 0; i < N; ++i) {
            W.col(i) = (model.NodePosition(eq.x, i, n - 1) - eq.ee_position()).normalized();
          }
          const Eigen::VectorXd mass = MassMatrixDiagonal(model, eq.L);
          const Eigen::Vector3d load = robot.ee_mass * a + mass.tail<3>()[2] * model.gravity() * Eigen::Vector3d::UnitZ();
          const TensionDistribution d = DistributeTensions(W, load, robot.tension_min, robot.tension_max);
          ASSERT_EQ(d.status, TensionStatus::kOptimal);
          EXPECT_TRUE(MatricesNear(eq.tension_ee_end, d.tensions, 1e-8)) << robot.name;
        }
      }
    }
  }
}

TEST(InverseKinematics, ActiveLowerBoundNearACorner) {
  const FeModel model(PaperRobot());
  const Eigen::Vector3d p(19.0, 5.0, 0.0);  // near anchors 0 and 3: cable 1 goes to T_min
  for (IkMethod method : {IkMethod::kMassless, IkMethod::kSag}) {
    const Equilibrium eq = SolveInverseKinematics(model, p, Eigen::Vector3d::Zero(), method);
    if (method == IkMethod::kSag) {
      EXPECT_NEAR(eq.tension_ee_end[1], model.robot().tension_min, 1e-7);
      EXPECT_LT((eq.ee_position() - p).norm(), 1e-9);
    }
    EXPECT_GE(eq.tension_ee_end.minCoeff(), model.robot().tension_min - 1.0);
  }
}

// With n = 50 the 40 m of cable 2 weigh so much that its EE-end tension at (15, 10, 0) cannot be
// T_min = 10 N on its taut branch (docs/model.md §3): its bound is raised to 1.0001 × its least
// taut-branch tension, where its lowest point reaches its EE end (≈ 37.9 N; the first release
// raised it to its fold, ≈ 11.3 N, a loop below the EE), and the EE still sits at p.
TEST(InverseKinematics, LeastEeEndTensionOfAHangingCableBecomesItsBound) {
  RobotDescription robot = PaperRobot();
  robot.elements_per_cable = 50;
  const FeModel model(robot);
  const Eigen::Vector3d p(15.0, 10.0, 0.0);
  const Equilibrium eq = SolveInverseKinematics(model, p, Eigen::Vector3d::Zero(), IkMethod::kSag);
  EXPECT_LT((eq.ee_position() - p).norm(), 1e-9);
  // Independent check of "least": bisection in L on chains solved cold, on whether the cable's
  // last node is at or above the EE (the taut branch's end).
  const CableSpec spec{model.axial_stiffness(2), model.mass_per_length(2), 50, model.gravity()};
  double a = eq.L[2] - 3.0, b = eq.L[2] + 20.0, least = 0.0;
  for (int it = 0; it < 100; ++it) {
    const double mid = 0.5 * (a + b);
    const CableChain c = SolveCableChain(model.anchor(2), p, mid, spec);
    if (c.nodes(2, 49) >= p.z()) {
      a = mid, least = c.tension_ee_end();
    } else {
      b = mid;
    }
  }
  EXPECT_GT(least, 11.6);  // above the fold's 11.3 N
  EXPECT_NEAR(eq.tension_ee_end[2], 1.0001 * least, 1e-6 * least);
  // And the cable's last node is not below the EE.
  EXPECT_GE(model.NodePosition(eq.x, 2, 49).z(), p.z() - 1e-9);
}

// Cables 12× heavier than the paper's (ρ = 0.5 kg/m, 13.5 kg each): the massless tensions are
// below what the cables need, the frozen-direction fixed point fails from them, and continuation
// in the cable weight finds the sag-compensated state (the EE at p, four equal tensions).
TEST(InverseKinematics, HeavyCablesThroughContinuationInTheWeight) {
  RobotDescription robot = PaperRobot();
  for (auto& c : robot.cables) c.mass_per_length = 0.5;
  const FeModel model(robot);
  const Equilibrium eq = SolveInverseKinematics(model, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                                IkMethod::kSag);
  EXPECT_LT(eq.ee_position().norm(), 1e-9);
  for (int i = 1; i < 4; ++i) EXPECT_NEAR(eq.tension_ee_end[i], eq.tension_ee_end[0], 1e-8 * eq.tension_ee_end[0]);
  EXPECT_GT(eq.tension_ee_end[0], 250.0);  // the light-cable value is 145 N
}

TEST(InverseKinematics, WarmStartGivesTheSameState) {
  const FeModel model(testing::ThreeCableRobot());
  const Equilibrium a = SolveInverseKinematics(model, {1.0, 1.0, 0.0}, Eigen::Vector3d::Zero(), IkMethod::kSag);
  const Eigen::Vector3d p(1.05, 0.97, 0.02);
  const Equilibrium cold = SolveInverseKinematics(model, p, Eigen::Vector3d::Zero(), IkMethod::kSag);
  const Equilibrium warm = SolveInverseKinematics(model, p, Eigen::Vector3d::Zero(), IkMethod::kSag, &a);
  EXPECT_TRUE(MatricesNear(warm.L, cold.L, 1e-12));
  EXPECT_TRUE(MatricesNear(warm.x, cold.x, 1e-10));
}

void ExpectUnreachable(const FeModel& model, const Eigen::Vector3d& p, IkMethod method,
                       const std::string& p_text, const std::string& detail) {
  try {
    SolveInverseKinematics(model, p, Eigen::Vector3d::Zero(), method);
    ADD_FAILURE() << "expected an InputError for " << p_text;
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("p = " + p_text), std::string::npos) << message;
    EXPECT_NE(message.find("unreachable"), std::string::npos) << message;
    EXPECT_NE(message.find(detail), std::string::npos) << message;
  }
}

TEST(InverseKinematics, UnreachablePointsNamePAndTheCable) {
  const FeModel model(PaperRobot());
  for (IkMethod method : {IkMethod::kMassless, IkMethod::kSag}) {
    ExpectUnreachable(model, {0, 0, 12}, method, "(0, 0, 12)", "cable");          // above the anchors
    // Outside the span: the massless distribution needs a cable below T_min; the sag IK proves that
    // no configuration keeps every cable on its taut branch (and finds none before the folds).
    ExpectUnreachable(model, {30, 0, 0}, method, "(30, 0, 0)",
                      method == IkMethod::kMassless ? "below its T_min" : "on its taut branch");
    ExpectUnreachable(model, {20, 15, 10}, method, "(20, 15, 10)", "anchor of cable 0");
  }
  RobotDescription weak = PaperRobot();
  weak.tension_max = 100.0;  // the centre needs 145 N per cable
  const FeModel weak_model(weak);
  ExpectUnreachable(weak_model, {0, 0, 0}, IkMethod::kMassless, "(0, 0, 0)", "above its T_max");
}

// With T_min = 0.5 N the distribution puts cable 1 at its lower bound near the corner (19, 5, 0),
// but 40 m of cable weigh 16 N: no length lets its last element carry so little at p. The sag IK
// raises that cable's bound to its least EE-end tension (≈ 9 N, a 55 m loop) and still puts the
// EE at p.
TEST(InverseKinematics, CableThatCannotCarryTheLowerBoundGetsItsLeastTension) {
  RobotDescription robot = PaperRobot();
  robot.tension_min = 0.5;
  const FeModel model(robot);
  const Eigen::Vector3d p(19.0, 5.0, 0.0);
  const Equilibrium eq = SolveInverseKinematics(model, p, Eigen::Vector3d::Zero(), IkMethod::kSag);
  EXPECT_LT((eq.ee_position() - p).norm(), 1e-9);
  EXPECT_GT(eq.tension_ee_end[1], 5.0);
  EXPECT_LT(eq.tension_ee_end[1], 12.0);
  // The massless method knows nothing of the weight: cable 1 at 0.5 N, and the EE sags away.
  const Equilibrium massless = SolveInverseKinematics(model, p, Eigen::Vector3d::Zero(), IkMethod::kMassless);
  EXPECT_GT((massless.ee_position() - p).norm(), 1e-3);
}

}  // namespace
}  // namespace cdpm
