#include "cdpm/design/static_equilibrium.h"

#include <gtest/gtest.h>

#include <random>

#include "cdpm/design/cable_chain.h"
#include "cdpm/design/cable_element.h"
#include "cdpm/design/fe_forces.h"
#include "cdpm/runtime/input_error.h"
#include "model_test_util.h"

namespace cdpm {
namespace {

using testing::MatricesNear;

Eigen::VectorXd Chords(const FeModel& model, const Eigen::Vector3d& p) {
  Eigen::VectorXd c(model.num_cables());
  for (int i = 0; i < model.num_cables(); ++i) c[i] = (model.anchor(i) - p).norm();
  return c;
}

void ExpectAllTaut(const FeModel& model, const Equilibrium& eq) {
  for (int i = 0; i < model.num_cables(); ++i) {
    for (int k = 1; k <= model.elements_per_cable(); ++k) {
      EXPECT_FALSE(EvaluateCableElement(model.NodePosition(eq.x, i, k - 1), model.NodePosition(eq.x, i, k),
                                        model.ElementLength(eq.L, i), model.axial_stiffness(i))
                       .slack)
          << "cable " << i << " element " << k;
    }
  }
}

// Heavily sagging cables (L 30 % longer than the chords to the centre; straight chords would be
// slack everywhere) converge, for N = 3, 4, 5 and n up to 40.
TEST(StaticEquilibrium, ConvergesWithHeavilySaggingCables) {
  for (RobotDescription robot : {PaperRobot(), testing::ThreeCableRobot(), testing::FiveCableRobot()}) {
    for (int n : {2, 10, 40}) {
      robot.elements_per_cable = n;
      const FeModel model(robot);
      const Eigen::VectorXd L = 1.3 * Chords(model, {0.5, -0.3, 0.0});
      const Equilibrium eq = SolveEquilibrium(model, L);
      Eigen::VectorXd F;
      ComputeForces(model, eq.x, L, &F);
      EXPECT_EQ(F.cwiseAbs().maxCoeff(), eq.residual);
      EXPECT_LT(eq.residual, 1e-7) << robot.name << " n = " << n;
      ExpectAllTaut(model, eq);
      // The EE hangs well below the centre.
      EXPECT_LT(eq.ee_position().z(), -5.0);
    }
  }
}

// The equilibrium is a minimum of the total potential energy (elastic + gravity).
TEST(StaticEquilibrium, IsAMinimumOfThePotentialEnergy) {
  const FeModel model(testing::FiveCableRobot());
  const Eigen::VectorXd L = 1.05 * Chords(model, {2.0, 1.0, -1.0});
  const Equilibrium eq = SolveEquilibrium(model, L);
  auto energy = [&](const Eigen::VectorXd& x) {
    return ElasticEnergy(model, x, L) + GravityEnergy(model, x, L);
  };
  std::mt19937 rng(3);
  std::normal_distribution<double> normal;
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd dx(model.num_dofs());
    for (int j = 0; j < dx.size(); ++j) dx[j] = 1e-3 * normal(rng);
    EXPECT_GT(energy(eq.x + dx), energy(eq.x));
  }
}

// Warm start (full sparse Newton) and cold start (condensed chains) reach the same state.
TEST(StaticEquilibrium, WarmAndColdStartAgree) {
  RobotDescription robot = PaperRobot();
  robot.elements_per_cable = 8;
  const FeModel model(robot);
  const Eigen::VectorXd L0 = 0.999 * Chords(model, {3.1, -2.4, 0.7});
  const Equilibrium a = SolveEquilibrium(model, L0);
  Eigen::VectorXd L1 = L0;
  L1[2] += 0.05;
  const Equilibrium cold = SolveEquilibrium(model, L1);
  const Equilibrium warm = SolveEquilibrium(model, L1, {}, &a.x);
  EXPECT_TRUE(MatricesNear(warm.x, cold.x, 1e-12));
  EXPECT_LT(warm.residual, 1e-8);
  EXPECT_TRUE(MatricesNear(warm.tension_ee_end, EeEndTensions(model, warm.x, L1), 0.0));
}

// An external EE force (d'Alembert) is balanced: the cables carry weight minus it.
TEST(StaticEquilibrium, BalancesTheExternalEeForce) {
  const FeModel model(testing::ThreeCableRobot());
  EquilibriumOptions options;
  options.ee_force = Eigen::Vector3d(4.0, -7.0, 30.0);
  const Eigen::VectorXd L = 1.01 * Chords(model, {1.0, 2.0, -3.0});
  const Equilibrium eq = SolveEquilibrium(model, L, options);
  Eigen::VectorXd F;
  ComputeForces(model, eq.x, L, &F);
  EXPECT_TRUE(MatricesNear(F.tail<3>(), -options.ee_force, 1e-10));
}

// The exact chain (constant horizontal tension, vertical components growing by the weight ρ·l·g
// of each interior node; e.g. Irvine, Cable Structures, 1981, §2 for the discrete chain) is the
// FE equilibrium of every cable, to solver tolerance.
TEST(StaticEquilibrium, EveryCableIsTheExactChain) {
  RobotDescription robot = testing::FiveCableRobot();
  robot.elements_per_cable = 12;
  const FeModel model(robot);
  const Eigen::VectorXd L = 1.02 * Chords(model, {-1.0, 2.0, 0.5});
  const Equilibrium eq = SolveEquilibrium(model, L);
  const int n = model.elements_per_cable();
  for (int i = 0; i < model.num_cables(); ++i) {
    const double l = model.ElementLength(L, i), w = model.mass_per_length(i) * l * model.gravity();
    std::vector<Eigen::Vector3d> tau;
    for (int k = 1; k <= n; ++k) {
      const CableElementState s = EvaluateCableElement(model.NodePosition(eq.x, i, k - 1),
                                                       model.NodePosition(eq.x, i, k), l,
                                                       model.axial_stiffness(i));
      tau.push_back(s.tension * s.direction);
    }
    // Solver tolerance: the node balance is the FE residual itself.
    const double tolerance = 2 * eq.residual;
    EXPECT_LT(eq.residual, 1e-8);
    for (int k = 1; k < n; ++k) {
      // Horizontal components constant, vertical ones differ by one node weight.
      EXPECT_NEAR((tau[k] - tau[k - 1]).head<2>().norm(), 0.0, tolerance) << i << " " << k;
      EXPECT_NEAR(tau[k].z() - tau[k - 1].z(), w, tolerance) << i << " " << k;
    }
    // The independent chain solver between the anchor and the EE found gives the same nodes.
    const CableChain chain = SolveCableChain(model.anchor(i), eq.ee_position(), L[i],
                                             CableSpec{model.axial_stiffness(i), model.mass_per_length(i), n,
                                                       model.gravity()});
    EXPECT_LT(CableChainInteriorForces(chain.nodes, L[i], CableSpec{model.axial_stiffness(i),
              model.mass_per_length(i), n, model.gravity()}).cwiseAbs().maxCoeff(), 1e-8);
    for (int k = 1; k < n; ++k) {
      EXPECT_LT((chain.nodes.col(k) - model.NodePosition(eq.x, i, k)).norm(), 1e-11) << i << " " << k;
    }
  }
}

// A weightless single-element cable longer than its chord is slack at the solution: an error
// naming the cable, the element and the residual.
TEST(StaticEquilibrium, SlackCableIsAnErrorNamingIt) {
  RobotDescription robot = PaperRobot();
  robot.elements_per_cable = 1;
  for (auto& c : robot.cables) c.mass_per_length = 0.0;
  const FeModel model(robot);
  Eigen::VectorXd L = 0.999 * Chords(model, {0.0, 0.0, 0.0});
  L[3] *= 1.5;
  try {
    SolveEquilibrium(model, L);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("cable 3 element 1 is slack"), std::string::npos) << message;
    EXPECT_NE(message.find("residual"), std::string::npos) << message;
  }
}

// A cable ten times longer than its chord with only 5 elements hangs in a loop whose bottom
// element carries no tension: slack at the equilibrium, an error naming cable and element. With 50
// elements the same cable is a taut (deep) chain and converges.
TEST(StaticEquilibrium, LoopedCableWithASlackElementIsNamed) {
  RobotDescription robot = PaperRobot();
  for (int n : {5, 50}) {
    robot.elements_per_cable = n;
    const FeModel model(robot);
    Eigen::VectorXd L = 0.999 * Chords(model, {0.0, 0.0, 0.0});
    L[2] *= 10.0;
    if (n == 50) {
      const Equilibrium eq = SolveEquilibrium(model, L);
      EXPECT_LT(eq.residual, 1e-7);
      ExpectAllTaut(model, eq);
      continue;
    }
    try {
      SolveEquilibrium(model, L);
      ADD_FAILURE() << "expected an InputError";
    } catch (const InputError& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find("cable 2"), std::string::npos) << message;
      EXPECT_NE(message.find("element 3 of 5 is slack"), std::string::npos) << message;
    }
  }
}

TEST(StaticEquilibrium, NoConvergenceNamesTheResidualAndWhere) {
  const FeModel model(PaperRobot());
  EquilibriumOptions options;
  options.max_iterations = 1;
  try {
    SolveEquilibrium(model, 1.2 * Chords(model, {0.0, 0.0, 0.0}), options);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("no convergence"), std::string::npos) << message;
    EXPECT_NE(message.find("largest residual"), std::string::npos) << message;
    EXPECT_NE(message.find("the EE"), std::string::npos) << message;
  }
}

TEST(StaticEquilibrium, RejectsBadLengths) {
  const FeModel model(PaperRobot());
  EXPECT_THROW(SolveEquilibrium(model, Eigen::VectorXd::Ones(3)), InputError);
  EXPECT_THROW(SolveEquilibrium(model, Eigen::Vector4d(1, 2, -3, 4)), InputError);
}

}  // namespace
}  // namespace cdpm
