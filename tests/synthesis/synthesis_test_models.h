#pragma once
// Small LinearModels with closed-form closed loops, shared by the synthesis tests.
#include <Eigen/Core>

#include "cdpm/design/linear_model.h"

namespace cdpm::testing {

// Three decoupled unit-mass axes (the EE's x, y, z; ee_dof = 0), one "cable" per axis, realising
// Preumont's integral-force-feedback cubic: with the rate law ΔL̇_a = −K_T,aa ΔT_a and K_L = 0,
// axis a's closed loop is s³ + g_a s² + Ω_a² s + g_a ω_a² with g_a = −K_T,aa (D_aa = −1):
//   K = diag(Ω²), B = I, C = diag(Ω² − ω²), D = −I  (zeros: Ω² + C B / D = ω²).
inline LinearModel IffModel(const Eigen::Vector3d& big_omega, const Eigen::Vector3d& small_omega) {
  LinearModel model;
  model.mass = Eigen::Matrix3d::Identity();
  model.damping = Eigen::Matrix3d::Zero();
  model.stiffness = big_omega.cwiseAbs2().asDiagonal();
  model.input = Eigen::Matrix3d::Identity();
  model.output = (big_omega.cwiseAbs2() - small_omega.cwiseAbs2()).asDiagonal();
  model.feedthrough = -Eigen::Vector3d::Ones();
  model.participation_weight = Eigen::Vector3d::Ones();
  model.ee_dof = 0;
  return model;
}

}  // namespace cdpm::testing

#include "cdpm/design/inverse_kinematics.h"
#include "cdpm/design/linearization.h"

namespace cdpm::testing {

// The paper robot (model.md §1) linearised at p with sag-compensated IK, at rest, with
// n elements per cable and Rayleigh β [s].
inline LinearModel PaperLinearModel(const Eigen::Vector3d& p, int elements_per_cable = 5,
                                    double beta = 1e-5, double rho_scale = 1.0) {
  RobotDescription robot = PaperRobot();
  robot.elements_per_cable = elements_per_cable;
  robot.rayleigh_beta = beta;
  for (CableProperties& cable : robot.cables) cable.mass_per_length *= rho_scale;
  const FeModel fe(robot);
  const Equilibrium equilibrium =
      SolveInverseKinematics(fe, p, Eigen::Vector3d::Zero(), IkMethod::kSag);
  return Linearize(fe, equilibrium);
}

}  // namespace cdpm::testing
