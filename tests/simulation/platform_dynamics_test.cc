// The rigid platform's Newton–Euler dynamics in time (design/simulation/src/platform_dynamics.h)
// against the model's own functions and against physics nobody here wrote:
// - forces, tangent and mass at rest are the model's (ComputePlatformForces, PlatformMassMatrix);
// - energy without gravity and damping is conserved to the integrator's order (halving h);
// - the rotation stays on SO(3) to round-off over a long tumbling run;
// - the quadrifilar pendulum's torsion ω² = g r²/(k² L) and vertical bounce ω² = N (EA + T)/(m L_c)
//   measured from the simulated time response;
// - the point-mass limit (every attachment at G, tiny inertia) follows the point-mass FE dynamics;
// - a small free response along a mode of LinearizePlatform keeps its shape and frequency.
#include "platform_dynamics.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <cstdio>
#include <vector>

#include "cdpm/design/fe_model.h"
#include "cdpm/design/modal_analysis.h"
#include "cdpm/design/platform_forces.h"
#include "cdpm/design/platform_linearization.h"
#include "cdpm/design/platform_statics.h"
#include "cdpm/design/static_equilibrium.h"
#include "cdpm/design/time_integration.h"
#include "discrete_fit.h"
#include "fixed_lengths.h"
#include "model/platform_test_util.h"

namespace cdpm {
namespace {

using detail::PlatformDynamics;
using testing::FixedLengths;
using testing::MatricesNear;

// [nodes; p; φ], R = exp([φ]×): SimulationInitialState's convention.
Eigen::VectorXd StateVector(const PlatformState& q) {
  Eigen::VectorXd x(q.nodes.size() + 6);
  x << q.nodes, q.position, RotationVector(q.rotation);
  return x;
}

// Kinetic ½ q̇ᵀ M q̇ (the model's mass matrix) + strain Σ ½ (EA/l)(c − l)² + weight, from the model's
// node positions: independent of the dynamics' assembly.
double Energy(const PlatformModel& model, const PlatformState& q, const Eigen::VectorXd& v, const Eigen::VectorXd& L) {
  double e = 0.5 * v.dot(PlatformMassMatrix(model, q, L) * v);
  const int n = model.elements_per_cable();
  const double g = model.gravity();
  e += model.platform_mass() * g * q.position.z();
  for (int i = 0; i < model.num_cables(); ++i) {
    const double l = model.ElementLength(L, i), rho = model.mass_per_length(i);
    for (int k = 1; k <= n; ++k) {
      const double c = (model.NodePosition(q, i, k) - model.NodePosition(q, i, k - 1)).norm();
      if (c > l) e += 0.5 * model.axial_stiffness(i) / l * (c - l) * (c - l);
      const double z = model.NodePosition(q, i, k).z();
      e += (k < n ? rho * l : 0.5 * rho * l) * g * z;  // the end node's share rides at a_i
    }
  }
  return e;
}

Eigen::MatrixXd Dense(const Eigen::SparseMatrix<double>& m) { return Eigen::MatrixXd(m); }

TEST(PlatformDynamics, ForcesTangentAndMassAtRestAreTheModels) {
  for (int layout : {0, 2}) {
    const PlatformModel model(testing::PlatformLayout(layout));
    PlatformState q;
    Eigen::VectorXd L;
    testing::GenericPlatformConfiguration(model, {0.3, -0.4, 2.0}, {0.05, -0.02, 0.08}, 7u, &q, &L);
    FixedLengths lengths(L);
    PlatformDynamics dynamics(model, &lengths);
    Eigen::VectorXd x = StateVector(q);
    dynamics.AdoptInitialState(&x);
    EXPECT_EQ(x.tail<3>(), Eigen::Vector3d::Zero());
    const PlatformState at = dynamics.State(x);
    EXPECT_TRUE(MatricesNear(at.rotation, q.rotation, 1e-15));
    const Eigen::VectorXd v = Eigen::VectorXd::Zero(model.num_dofs());
    Eigen::VectorXd f = Eigen::VectorXd::Constant(model.num_dofs(), NAN);
    Eigen::SparseMatrix<double> K = dynamics.pattern(), M = dynamics.pattern();
    dynamics.Evaluate(0.0, x, v, &f, &K, nullptr);
    dynamics.MassAt(0.0, x, &M);
    Eigen::VectorXd F;
    Eigen::MatrixXd K_model;
    ComputePlatformForces(model, at, L, &F, &K_model);
    // The tangent's θθ block symmetrised (the Jacobian the modified Newton factorises).
    const int T = model.platform_dof() + 3;
    const Eigen::Matrix3d k_tt = K_model.block<3, 3>(T, T);
    K_model.block<3, 3>(T, T) = 0.5 * (k_tt + k_tt.transpose());
    const double force_scale = PlatformEeEndTensions(model, at, L).maxCoeff();
    EXPECT_TRUE(MatricesNear(f, F, 1e-13, force_scale)) << "layout " << layout;
    EXPECT_TRUE(MatricesNear(Dense(K), K_model, 1e-13)) << "layout " << layout;
    EXPECT_TRUE(MatricesNear(Dense(M), PlatformMassMatrix(model, at, L), 1e-15)) << "layout " << layout;
    // The element tensions are the model's at the attachment and the anchor.
    const Eigen::MatrixXd& te = dynamics.element_tensions();
    EXPECT_TRUE(MatricesNear(te.col(te.cols() - 1), PlatformEeEndTensions(model, at, L), 1e-14));
    EXPECT_TRUE(MatricesNear(te.col(0), PlatformAnchorEndTensions(model, at, L), 1e-14));
  }
}

struct EnergyRun {
  double max_energy_error = 0.0;  // max |E(t) − E(0)| [J]
  double energy = 0.0;            // E(0), kinetic + strain [J]
  double kinetic = 0.0;           // E(0)'s kinetic part [J]
  double max_momentum_error = 0.0;  // free body: max |H(t) − H(0)|, H = I ω (world) [N m s]
  double orthogonality = 0.0;     // max ‖RᵀR − I‖∞ over the run
  double determinant_error = 0.0; // max |det R − 1|
  double max_angle = 0.0;         // the largest |rotation vector of R(t) R(0)ᵀ| [rad]
  double min_tension = INFINITY;  // over the run [N]
};

// 10 s with the trapezoidal rule (ρ∞ = 1) from (q, v) under fixed lengths L, without gravity or
// damping (the robot's).
EnergyRun RunEnergy(const PlatformModel& model, const PlatformState& q, const Eigen::VectorXd& v0,
                    const Eigen::VectorXd& L, double h) {
  FixedLengths lengths(L);
  PlatformDynamics dynamics(model, &lengths);
  Eigen::VectorXd x = StateVector(q);
  dynamics.AdoptInitialState(&x);
  GeneralizedAlphaIntegrator integrator(&dynamics, 1.0, 30, 1e-13);
  integrator.Initialize(0.0, x, v0);
  EnergyRun run;
  run.energy = Energy(model, dynamics.State(integrator.x()), v0, L);
  run.kinetic = 0.5 * v0.dot(PlatformMassMatrix(model, q, L) * v0);
  const Eigen::Vector3d momentum0 = model.WorldInertia(q.rotation) * v0.tail<3>();
  const int steps = static_cast<int>(std::lround(10.0 / h));
  for (int k = 0; k < steps; ++k) {
    const IntegratorStats stats = integrator.Step(h);
    EXPECT_TRUE(stats.converged) << "step " << k;
    if (!stats.converged) break;
    const PlatformState now = dynamics.State(integrator.x());
    run.max_energy_error = std::max(run.max_energy_error, std::abs(Energy(model, now, integrator.v(), L) - run.energy));
    const Eigen::Vector3d momentum = model.WorldInertia(now.rotation) * integrator.v().tail<3>();
    run.max_momentum_error = std::max(run.max_momentum_error, (momentum - momentum0).norm());
    const Eigen::Matrix3d& R = now.rotation;
    run.orthogonality = std::max(run.orthogonality,
                                 (R.transpose() * R - Eigen::Matrix3d::Identity()).lpNorm<Eigen::Infinity>());
    run.determinant_error = std::max(run.determinant_error, std::abs(R.determinant() - 1.0));
    run.max_angle = std::max(run.max_angle, RotationVector(R * q.rotation.transpose()).norm());
    run.min_tension = std::min(run.min_tension, dynamics.element_tensions().minCoeff());
  }
  return run;
}

// Layout 2 (eight cables, n = 2) made fully constrained (every other anchor and attachment
// mirrored below G: without gravity a suspended robot has no taut equilibrium), pretensioned by
// lengths 0.5 % short of the chords, from its equilibrium with the platform thrown at 0.06 m/s and
// 0.2 rad/s: the cables and the platform exchange energy.
TEST(PlatformDynamics, EnergyOfPlatformAndCablesIsConservedToSecondOrder) {
  RobotDescription robot = testing::PlatformLayout(2);
  robot.gravity = 0.0;
  robot.elements_per_cable = 2;
  for (int i = 1; i < robot.num_cables(); i += 2) {
    robot.anchors[i].z() = -robot.anchors[i].z();
    robot.platform->attachments[i].z() = -robot.platform->attachments[i].z();
  }
  const PlatformModel model(robot);
  const PlatformState straight = model.StraightState(Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity());
  Eigen::VectorXd L(model.num_cables());
  for (int i = 0; i < model.num_cables(); ++i) {
    L[i] = 0.995 * (model.NodePosition(straight, i, model.elements_per_cable()) - model.anchor(i)).norm();
  }
  const PlatformEquilibrium eq = SolvePlatformEquilibrium(model, L, straight);
  Eigen::VectorXd v = Eigen::VectorXd::Zero(model.num_dofs());
  v.tail<6>() << 0.05, -0.03, 0.02, 0.1, -0.08, 0.15;
  const double h = 4e-4;
  const EnergyRun coarse = RunEnergy(model, eq.state, v, L, h), fine = RunEnergy(model, eq.state, v, L, h / 2);
  std::printf("platform and cables: energy error h %.3g J, h/2 %.3g J (ratio %.3f; kinetic energy at the start %.4g J); "
              "min tension %.4g N\n",
              coarse.max_energy_error, fine.max_energy_error, coarse.max_energy_error / fine.max_energy_error,
              coarse.kinetic, fine.min_tension);
  ASSERT_GT(fine.min_tension, 0.0);  // never slack: the force is smooth, the order argument holds
  // Generalised-α with ρ∞ = 1 (the trapezoidal rule, and its Lie-group form on the rotation) is
  // second order: the energy error, bounded without drift, falls by 4 when h halves.
  EXPECT_NEAR(coarse.max_energy_error / fine.max_energy_error, 4.0, 0.6);
  EXPECT_LT(coarse.max_energy_error, 1e-3 * coarse.kinetic);
  EXPECT_LT(fine.orthogonality, 2e-15);
}

// Every cable slack (lengths twice the chords), no cable mass: the platform is a free rigid body
// (Euler's equations), spun near its intermediate axis, so it tumbles through large rotations.
// Its energy and its angular momentum I ω (world frame) are conserved to second order; R stays on
// SO(3) to round-off.
TEST(PlatformDynamics, FreeRigidBodyTumblesOnSO3ConservingEnergyAndMomentum) {
  RobotDescription robot = testing::PlatformLayout(0);
  robot.gravity = 0.0;
  robot.elements_per_cable = 1;
  for (CableProperties& c : robot.cables) c.mass_per_length = 0.0;
  const PlatformModel model(robot);
  PlatformState q = model.StraightState({0.0, 0.0, 2.0}, RotationFromVector(model.platform().orientation));
  Eigen::VectorXd L(model.num_cables());
  for (int i = 0; i < model.num_cables(); ++i) L[i] = 2.0 * (model.NodePosition(q, i, 1) - model.anchor(i)).norm();
  Eigen::VectorXd v = Eigen::VectorXd::Zero(model.num_dofs());
  // ω mostly about the body's intermediate principal axis, plus a little of the others.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> principal(model.platform().inertia);
  v.tail<3>() = q.rotation * (2.0 * principal.eigenvectors().col(1) + 0.05 * principal.eigenvectors().col(0) +
                              0.05 * principal.eigenvectors().col(2));
  const double h = 1e-3;
  const EnergyRun coarse = RunEnergy(model, q, v, L, h), fine = RunEnergy(model, q, v, L, h / 2);
  const double momentum = (model.WorldInertia(q.rotation) * v.tail<3>()).norm();
  std::printf("free body: energy error h %.3g J, h/2 %.3g J (ratio %.3f, E = %.4g J); momentum error %.3g, %.3g "
              "(ratio %.3f, |H| = %.4g); RtR - I %.3g, det - 1 %.3g; largest angle %.3g rad\n",
              coarse.max_energy_error, fine.max_energy_error, coarse.max_energy_error / fine.max_energy_error,
              coarse.energy, coarse.max_momentum_error, fine.max_momentum_error,
              coarse.max_momentum_error / fine.max_momentum_error, momentum, fine.orthogonality,
              fine.determinant_error, fine.max_angle);
  EXPECT_EQ(fine.min_tension, 0.0);  // all slack: no cable force
  EXPECT_GT(fine.max_angle, 3.0);    // it turned over
  EXPECT_NEAR(coarse.max_energy_error / fine.max_energy_error, 4.0, 0.6);
  EXPECT_NEAR(coarse.max_momentum_error / fine.max_momentum_error, 4.0, 0.6);
  EXPECT_LT(coarse.max_energy_error, 1e-3 * coarse.energy);
  EXPECT_LT(fine.orthogonality, 2e-15);
  EXPECT_LT(fine.determinant_error, 2e-15);
}

// The angular frequency of a sampled free oscillation (one complex pair) [rad/s].
double MeasuredFrequency(const std::vector<double>& samples, double h) {
  return std::arg(testing::FitDiscretePair(samples)) / h;
}

TEST(PlatformDynamics, QuadrifilarTorsionAndBounceFromTheTimeResponse) {
  const testing::Quadrifilar c;
  const PlatformModel model(c.Robot());
  const double g = model.gravity(), T = c.m * g / 4, Lc = c.H;
  const Eigen::VectorXd L = Eigen::VectorXd::Constant(4, c.H / (1.0 + T / c.ea));
  const PlatformEquilibrium eq =
      SolvePlatformEquilibrium(model, L, model.StraightState(Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity()));
  const double r2 = c.a * c.a + c.b * c.b;
  struct Case {
    const char* name;
    double omega;  // the closed form [rad/s]
    int velocity_dof;
    double initial_velocity;
  };
  const int P = model.platform_dof();
  const Case cases[] = {
      {"torsion", std::sqrt(g * r2 / (c.k * c.k * Lc)), P + 5, 1e-4},  // the quadrifilar pendulum
      {"bounce", std::sqrt(4 * (c.ea + T) / (c.m * Lc)), P + 2, 1e-6},  // N = 4 vertical cables
  };
  for (const Case& k : cases) {
    const double h = 0.02 / k.omega;  // ωh = 0.02, 1/314 of a period
    FixedLengths lengths(L);
    PlatformDynamics dynamics(model, &lengths);
    Eigen::VectorXd x = StateVector(eq.state), v = Eigen::VectorXd::Zero(model.num_dofs());
    v[k.velocity_dof] = k.initial_velocity;
    dynamics.AdoptInitialState(&x);
    GeneralizedAlphaIntegrator integrator(&dynamics, 1.0, 30, 1e-15);
    integrator.Initialize(0.0, x, v);
    std::vector<double> samples;
    for (int step = 0; step < 5 * 314; ++step) {  // five periods
      ASSERT_TRUE(integrator.Step(h).converged);
      samples.push_back(integrator.v()[k.velocity_dof]);
    }
    const double measured = MeasuredFrequency(samples, h);
    // The trapezoidal rule's own period elongation at ωh (its amplification matrix, closed form).
    const double discrete = k.omega / (1.0 + GeneralizedAlphaAccuracy(1.0, k.omega * h).period_ratio);
    std::printf("quadrifilar %s: simulated %.12g rad/s, closed form %.12g, with the step's period error %.12g\n",
                k.name, measured, k.omega, discrete);
    EXPECT_NEAR(measured, discrete, 1e-7 * k.omega) << k.name;
    EXPECT_NEAR(measured, k.omega, 1e-4 * k.omega) << k.name;
  }
}

TEST(PlatformDynamics, PointMassLimitFollowsThePointMassDynamics) {
  RobotDescription v1 = PaperRobot();
  v1.elements_per_cable = 3;
  const FeModel point(v1);
  const Equilibrium eq1 = SolveEquilibrium(point, Eigen::VectorXd::Constant(4, 26.9));
  const PlatformModel model(testing::PointMassLimit(v1));
  // A free vibration from the equilibrium with the EE pushed 3 mm aside and 2 mm up (a larger push
  // slackens elements, where round-off grows).
  Eigen::VectorXd x1 = eq1.x;
  x1.tail<3>() += Eigen::Vector3d(0.003, -0.001, 0.002);
  const Eigen::VectorXd v1_velocity = Eigen::VectorXd::Zero(point.num_dofs());
  FixedLengths lengths(eq1.L);
  detail::FeDynamics point_dynamics(point, &lengths);
  PlatformDynamics platform_dynamics(model, &lengths);
  Eigen::VectorXd x2(model.num_dofs()), v2_velocity = Eigen::VectorXd::Zero(model.num_dofs());
  x2 << x1, 0.1, 0.2, 0.3;  // any orientation: it is neutral
  platform_dynamics.AdoptInitialState(&x2);
  GeneralizedAlphaIntegrator a(&point_dynamics, 0.5, 30, 1e-13), b(&platform_dynamics, 0.5, 30, 1e-13);
  a.Initialize(0.0, x1, v1_velocity);
  b.Initialize(0.0, x2, v2_velocity);
  double worst = 0.0, moved = 0.0;
  for (int step = 0; step < 2000; ++step) {
    ASSERT_TRUE(a.Step(1e-3).converged);
    ASSERT_TRUE(b.Step(1e-3).converged);
    worst = std::max(worst, (b.x().head(model.platform_dof() + 3) - a.x()).lpNorm<Eigen::Infinity>());
    moved = std::max(moved, (a.x() - eq1.x).lpNorm<Eigen::Infinity>());
  }
  std::printf("point-mass limit: max |x_platform - x_point| %.3g m over 2 s (motion %.3g m)\n", worst, moved);
  EXPECT_LT(worst, 1e-10);
  EXPECT_GT(moved, 0.002);
  EXPECT_EQ(b.v().tail<3>(), Eigen::Vector3d::Zero());  // no moment ever turns it
}

TEST(PlatformDynamics, SmallFreeResponseFollowsTheLinearModelsMode) {
  const PlatformModel model(testing::PlatformLayout(0));
  PlatformState q;
  Eigen::VectorXd L;
  testing::GenericPlatformConfiguration(model, {0.3, -0.4, 2.0}, {0.05, -0.02, 0.08}, 7u, &q, &L);
  const PlatformEquilibrium eq = SolvePlatformEquilibrium(model, L, q);
  const LinearModel linear = LinearizePlatform(model, eq);
  const Modes modes = ComputeModes(linear);
  const int P = model.platform_dof();
  // The two lowest modes that move the platform most (π >= 0.5) and one that turns it.
  std::vector<int> picked;
  for (int j = 0; j < modes.frequencies_hz.size() && picked.size() < 3; ++j) {
    if (modes.ee_participation[j] >= 0.5) picked.push_back(j);
  }
  ASSERT_EQ(picked.size(), 3u);
  for (int j : picked) {
    const double omega = 2 * M_PI * modes.frequencies_hz[j];
    double off_mode_at[2] = {0.0, 0.0};
    for (int run = 0; run < 2; ++run) {
      const double amplitude = run == 0 ? 1e-5 : 1e-6;  // [m], the largest entry of the shape
      const Eigen::VectorXd phi = modes.shapes.col(j) * (amplitude / modes.shapes.col(j).lpNorm<Eigen::Infinity>());
      PlatformState start = eq.state;
      start.nodes += phi.head(P);
      start.position += phi.segment<3>(P);
      start.rotation = RotationFromVector(phi.segment<3>(P + 3)) * eq.state.rotation;
      FixedLengths lengths(eq.L);
      PlatformDynamics dynamics(model, &lengths);
      Eigen::VectorXd x = StateVector(start);
      dynamics.AdoptInitialState(&x);
      GeneralizedAlphaIntegrator integrator(&dynamics, 1.0, 30, 1e-14);
      integrator.Initialize(0.0, x, Eigen::VectorXd::Zero(model.num_dofs()));
      const double h = 0.02 / omega;
      const double phi_m_phi = phi.dot(linear.mass * phi);
      std::vector<double> modal;
      for (int step = 0; step < 3 * 314; ++step) {  // three periods
        ASSERT_TRUE(integrator.Step(h).converged);
        const PlatformState now = dynamics.State(integrator.x());
        Eigen::VectorXd delta(model.num_dofs());
        delta << now.nodes - eq.state.nodes, now.position - eq.state.position,
            RotationVector(now.rotation * eq.state.rotation.transpose());
        const double a = phi.dot(linear.mass * delta) / phi_m_phi;  // the modal coordinate
        modal.push_back(a);
        const Eigen::VectorXd rest = delta - a * phi;
        off_mode_at[run] = std::max(off_mode_at[run], std::sqrt(rest.dot(linear.mass * rest) / phi_m_phi));
      }
      const double measured = MeasuredFrequency(modal, h);
      const double discrete = omega / (1.0 + GeneralizedAlphaAccuracy(1.0, omega * h).period_ratio);
      std::printf("mode %d (%.6g Hz, participation %.3f), amplitude %.0e m: simulated %.10g rad/s, linear %.10g, "
                  "off-mode %.3g\n",
                  j, modes.frequencies_hz[j], modes.ee_participation[j], amplitude, measured, discrete,
                  off_mode_at[run]);
      // The nonlinear terms (cable sag, rotation) are O(amplitude) relative to the linear ones.
      EXPECT_NEAR(measured, discrete, (run == 0 ? 1e-6 : 1e-7) * omega) << "mode " << j;
      EXPECT_LT(off_mode_at[run], run == 0 ? 1e-3 : 1e-4) << "mode " << j;
    }
    // What leaves the mode is quadratic in the amplitude (relative: linear): a tenth at a tenth.
    EXPECT_NEAR(off_mode_at[0] / off_mode_at[1], 10.0, 1.0) << "mode " << j;
  }
}

}  // namespace
}  // namespace cdpm
