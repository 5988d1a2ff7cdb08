// The FE model in time (design/src/simulation/fe_dynamics.h) against the model's own functions,
// and the energy of the free machine.
#include "fe_dynamics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <random>

#include <Eigen/Dense>

#include "cdpm/design/fe_forces.h"
#include "cdpm/design/linearization.h"
#include "cdpm/design/modal_analysis.h"
#include "cdpm/design/static_equilibrium.h"
#include "cdpm/design/time_integration.h"
#include "fixed_lengths.h"

namespace cdpm {
namespace {

using testing::FixedLengths;

// Four cables from the vertices of a regular tetrahedron (circumradius 15 m) to an EE at the
// centre, no gravity: equal tensions balance, the cables are straight at equilibrium.
RobotDescription TetrahedronRobot(int elements, double gravity, MassModel mass_model) {
  RobotDescription robot = PaperRobot();
  const double c = 15.0 / std::sqrt(3.0);
  robot.anchors = {{c, c, c}, {c, -c, -c}, {-c, c, -c}, {-c, -c, c}};
  robot.elements_per_cable = elements;
  robot.gravity = gravity;
  robot.mass_model = mass_model;
  return robot;
}

// Straight-chord equilibrium of the tetrahedron robot at tension T: x* and L = |A|/(1 + T/EA).
void TetrahedronEquilibrium(const FeModel& model, double tension, Eigen::VectorXd* x, Eigen::VectorXd* L) {
  const int n = model.elements_per_cable();
  x->setZero(model.num_dofs());
  L->resize(model.num_cables());
  for (int i = 0; i < model.num_cables(); ++i) {
    (*L)[i] = model.anchor(i).norm() / (1.0 + tension / model.axial_stiffness(i));
    for (int k = 1; k < n; ++k) x->segment<3>(model.NodeDof(i, k)) = model.anchor(i) * (1.0 - double(k) / n);
  }
}

TEST(FeDynamics, AssemblyEqualsTheModelsForcesStiffnessAndMass) {
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.05);
  for (MassModel mass_model : {MassModel::kLumped, MassModel::kConsistent}) {
    RobotDescription robot = PaperRobot();
    robot.mass_model = mass_model;
    robot.elements_per_cable = 6;
    const FeModel model(robot);
    Eigen::VectorXd x, L;
    TetrahedronEquilibrium(FeModel(TetrahedronRobot(6, 9.81, mass_model)), 100.0, &x, &L);
    // The paper robot's anchors with the straight-chord nodes to the origin, jittered; lengths
    // such that one cable is slack.
    for (int i = 0; i < model.num_cables(); ++i) {
      L[i] = model.anchor(i).norm() * (i == 2 ? 1.01 : 0.999);
      for (int k = 1; k < 6; ++k) x.segment<3>(model.NodeDof(i, k)) = model.anchor(i) * (1.0 - k / 6.0);
    }
    for (int j = 0; j < x.size(); ++j) x[j] += noise(rng);
    FixedLengths lengths(L);
    detail::FeDynamics dynamics(model, &lengths);
    Eigen::VectorXd force = Eigen::VectorXd::Constant(model.num_dofs(), NAN), expected_force;
    Eigen::SparseMatrix<double> k = dynamics.pattern(), mass = dynamics.pattern(), expected_k;
    k.coeffs().setConstant(NAN);
    dynamics.Assemble(x, L, &force, &k);
    ComputeForcesSparse(model, x, L, &expected_force, &expected_k);
    EXPECT_LT((force - expected_force).norm(), 1e-12 * expected_force.norm());
    EXPECT_LT((Eigen::MatrixXd(k) - Eigen::MatrixXd(expected_k)).norm(),
              1e-12 * Eigen::MatrixXd(expected_k).norm());
    dynamics.AssembleMass(L, &mass);
    const Eigen::MatrixXd expected_mass = MassMatrix(model, L);
    EXPECT_LT((Eigen::MatrixXd(mass) - expected_mass).norm(), 1e-12 * expected_mass.norm());
    // Element tensions: the last column is the model's EE-end tension; a slack cable has zeros.
    EXPECT_LT((dynamics.element_tensions().col(5) - EeEndTensions(model, x, L)).norm(), 1e-9);
    EXPECT_LT((dynamics.element_tensions().col(0) - AnchorEndTensions(model, x, L)).norm(), 1e-9);
  }
}

TEST(FeDynamics, RayleighDampingForceAndTangent) {
  RobotDescription robot = TetrahedronRobot(4, 9.81, MassModel::kLumped);
  robot.rayleigh_alpha = 0.3;
  robot.rayleigh_beta = 2e-4;
  const FeModel model(robot);
  Eigen::VectorXd x, L;
  TetrahedronEquilibrium(model, 100.0, &x, &L);
  FixedLengths lengths(L);
  detail::FeDynamics dynamics(model, &lengths);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.2);
  Eigen::VectorXd v(model.num_dofs());
  for (int j = 0; j < v.size(); ++j) v[j] = noise(rng);
  Eigen::VectorXd f, f_still, expected;
  Eigen::SparseMatrix<double> k = dynamics.pattern(), c = dynamics.pattern();
  dynamics.Evaluate(0.0, x, v, &f, &k, &c);
  dynamics.Evaluate(0.0, x, Eigen::VectorXd::Zero(v.size()), &f_still, nullptr, nullptr);
  Eigen::MatrixXd k_dense;
  ComputeForces(model, x, L, &expected, &k_dense);
  const Eigen::MatrixXd c_expected = 0.3 * MassMatrix(model, L) + 2e-4 * k_dense;
  EXPECT_LT((f_still - expected).norm(), 1e-12 * expected.norm());
  EXPECT_LT((f - (expected - c_expected * v)).norm(), 1e-10 * (c_expected * v).norm());
  EXPECT_LT((Eigen::MatrixXd(c) - c_expected).norm(), 1e-12 * c_expected.norm());
}

// Total mechanical energy ½ vᵀMv + elastic + gravity, from the model's public functions.
double Energy(const FeModel& model, const Eigen::VectorXd& x, const Eigen::VectorXd& v,
              const Eigen::VectorXd& L) {
  return 0.5 * v.dot(MassMatrix(model, L) * v) + ElasticEnergy(model, x, L) + GravityEnergy(model, x, L);
}

struct EnergyRun {
  double max_error = 0.0;       // max_t |E(t) − E(0)| [J]
  double late_loss = 0.0;       // E(0) − mean of E over t ∈ [9, 10] s [J]
  double quadrature_sum = 0.0;  // Σ_k |Δx_kᵀ (K_{k+1} − K_k) Δx_k| / 12 [J]
  double perturbation = 0.0;    // E(0) − E(equilibrium) [J]
};

// The initial velocity: the EE and the cables' interior nodes set moving (scale 1: ~1 mm EE
// motion with ±50 % tension swings).
Eigen::VectorXd InitialVelocity(const FeModel& model, double scale) {
  Eigen::VectorXd v0 = Eigen::VectorXd::Zero(model.num_dofs());
  v0.tail<3>() << 0.05, 0.02, -0.03;  // [m/s]
  for (int i = 0; i < model.num_cables(); ++i) {
    const Eigen::Vector3d across = model.anchor(i).unitOrthogonal();
    for (int k = 1; k < 5; ++k) v0.segment<3>(model.NodeDof(i, k)) += 0.1 * std::sin(k * M_PI / 5) * across;
  }
  return scale * v0;
}

// 10 s of the free tetrahedron robot (no gravity, damping, control; fixed lengths) from the
// equilibrium with the initial velocity above.
EnergyRun RunFreeMachine(double rho_inf, double h, bool explicit_rk4, double scale = 1.0) {
  const FeModel model(TetrahedronRobot(5, 0.0, MassModel::kLumped));
  Eigen::VectorXd x0, L;
  TetrahedronEquilibrium(model, 100.0, &x0, &L);
  const Eigen::VectorXd v0 = InitialVelocity(model, scale);
  FixedLengths lengths(L);
  detail::FeDynamics dynamics(model, &lengths);
  EnergyRun run;
  const double e0 = Energy(model, x0, v0, L);
  run.perturbation = e0 - Energy(model, x0, Eigen::VectorXd::Zero(v0.size()), L);
  GeneralizedAlphaIntegrator ga(&dynamics, rho_inf, 30, 1e-12);
  Rk4Integrator rk4(&dynamics);
  ga.Initialize(0.0, x0, v0);
  rk4.Initialize(0.0, x0, v0);
  Eigen::VectorXd x_previous = x0, f;
  Eigen::MatrixXd k_previous, k;
  ComputeForces(model, x0, L, &f, &k_previous);
  const int steps = static_cast<int>(std::lround(10.0 / h));
  for (int step = 0; step < steps; ++step) {
    if (explicit_rk4) {
      rk4.Step(h);
    } else {
      EXPECT_TRUE(ga.Step(h).converged);
    }
    const Eigen::VectorXd& x = explicit_rk4 ? rk4.x() : ga.x();
    const Eigen::VectorXd& v = explicit_rk4 ? rk4.v() : ga.v();
    const double energy = Energy(model, x, v, L);
    run.max_error = std::max(run.max_error, std::abs(energy - e0));
    if (step >= steps - steps / 10) run.late_loss += (e0 - energy) / (steps / 10);
    if (explicit_rk4) continue;
    ComputeForces(model, x, L, &f, &k);
    const Eigen::VectorXd dx = x - x_previous;
    run.quadrature_sum += std::abs(dx.dot((k - k_previous) * dx)) / 12.0;
    x_previous = x;
    k_previous.swap(k);
  }
  return run;
}

TEST(FeDynamics, FreeMachineConservesEnergyToTheTrapezoidalRulesAccuracy) {
  // ρ∞ = 1 (αm = αf = 1/2, β = 1/4, γ = 1/2): x1 − x0 = h (v0 + v1)/2 and M (a0 + a1)/2 =
  // (f0 + f1)/2, so the kinetic energy gains exactly the trapezoid-rule work (f0 + f1)·Δx/2 and
  // the energy error of a step is that quadrature's error, −Δxᵀ K'(ξ) Δx / 12 (zero for a linear
  // system). Hence |E(t) − E(0)| <= Σ_k |Δx_kᵀ (K_{k+1} − K_k) Δx_k| / 12 to leading order (the
  // local errors alternate in sign, so the sum of their moduli is far from tight), plus the
  // Newton tolerance's work (1e-12 m · |f| per step, negligible).
  const EnergyRun run = RunFreeMachine(1.0, 1e-3, false);
  std::printf("energy: max error %.3g J, quadrature bound %.3g J, perturbation %.3g J\n",
              run.max_error, run.quadrature_sum, run.perturbation);
  EXPECT_LT(run.max_error, run.quadrature_sum);
  EXPECT_LT(run.max_error, 1e-3 * run.perturbation);
  // Second order: the error is bounded and scales with h².
  const EnergyRun half = RunFreeMachine(1.0, 0.5e-3, false);
  EXPECT_NEAR(run.max_error / half.max_error, 4.0, 1.5);
}

// The energy the integrators remove, mode by mode, as their closed forms on ẍ + ω²x = 0 say:
// each linear mode j of the free machine keeps |λ_j|^(2n) of its energy after n steps, with
//   generalised-α: |λ| = exp(−ξ̄ Ω̄), ξ̄ and Ω̄ = Ω/(1 + period error) from GeneralizedAlphaAccuracy;
//   RK4: |λ| = |1 + z + z²/2 + z³/6 + z⁴/24| at z = iΩ.
// The prediction uses the modes of the linearisation (ComputeModes) and the modal energies of
// the initial velocity. The motion is small (±10 % tension swings), so the modes exchange little
// energy; the simulated loss (energy averaged over the last second, where the algorithmic energy
// oscillates) must match the prediction within 10 %.
double PredictedLoss(double rho_inf, double h, bool rk4, double t) {
  const FeModel model(TetrahedronRobot(5, 0.0, MassModel::kLumped));
  Eigen::VectorXd x0, L;
  TetrahedronEquilibrium(model, 100.0, &x0, &L);
  Equilibrium eq;
  eq.x = x0;
  eq.L = L;
  eq.tension_ee_end = EeEndTensions(model, x0, L);
  eq.tension_anchor_end = AnchorEndTensions(model, x0, L);
  const LinearModel linear = Linearize(model, eq);
  const Modes modes = ComputeModes(linear);
  const Eigen::VectorXd v0 = InitialVelocity(model, 0.2);
  const Eigen::VectorXd modal_velocity = modes.shapes.transpose() * (linear.mass * v0);
  const double steps = t / h;
  double loss = 0.0;
  for (int j = 0; j < modes.frequencies_hz.size(); ++j) {
    const double omega_h = 2.0 * M_PI * modes.frequencies_hz[j] * h;
    double radius;
    if (rk4) {
      const std::complex<double> z(0.0, omega_h);
      radius = std::abs(1.0 + z + z * z / 2.0 + z * z * z / 6.0 + z * z * z * z / 24.0);
    } else {
      const OscillatorAccuracy acc = GeneralizedAlphaAccuracy(rho_inf, omega_h);
      radius = std::exp(-acc.damping_ratio * omega_h / (1.0 + acc.period_ratio));
    }
    loss += 0.5 * modal_velocity[j] * modal_velocity[j] * (1.0 - std::pow(radius, 2.0 * steps));
  }
  return loss;
}

TEST(FeDynamics, NumericalDissipationMatchesTheIntegratorsClosedForms) {
  struct Case { double rho_inf, h; bool rk4; };
  for (const Case& c : {Case{0.9, 1e-3, false}, Case{0.6, 1e-3, false}, Case{1.0, 2e-4, true}}) {
    const EnergyRun run = RunFreeMachine(c.rho_inf, c.h, c.rk4, 0.2);
    const double predicted = PredictedLoss(c.rho_inf, c.h, c.rk4, 9.5);
    std::printf("%s rho %.2g h %.2g: simulated loss %.4g J, predicted %.4g J (of %.4g J)\n",
                c.rk4 ? "rk4" : "generalized-alpha", c.rho_inf, c.h, run.late_loss, predicted,
                run.perturbation);
    EXPECT_NEAR(run.late_loss, predicted, 0.1 * predicted);
  }
}

}  // namespace
}  // namespace cdpm
