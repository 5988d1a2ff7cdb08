#pragma once
// Static equilibrium of the FE model for given unstressed lengths (docs/model.md §3).
#include <Eigen/Core>

#include "cdpm/design/fe_model.h"

namespace cdpm {

struct EquilibriumOptions {
  double force_tolerance = 1e-9;  // max |F_j| of the FE residual at the solution [N]
  int max_iterations = 100;       // Newton iterations of each (nested) solve
  // Constant external force on the EE [N], e.g. the d'Alembert force −m·a of an accelerating EE.
  Eigen::Vector3d ee_force = Eigen::Vector3d::Zero();
};

struct Equilibrium {
  Eigen::VectorXd x;                   // free coordinates, ndof [m]
  Eigen::VectorXd L;                   // unstressed lengths, N [m]
  Eigen::VectorXd tension_ee_end;      // last element of every cable, N [N]
  Eigen::VectorXd tension_anchor_end;  // first element of every cable, N [N]
  Eigen::Vector3d ee_force = Eigen::Vector3d::Zero();  // the external EE force it balances [N]
  int iterations = 0;                  // Newton iterations (outer EE iterations + FE polish)
  double residual = 0.0;               // max |F_j| of the FE residual [N]
  Eigen::Vector3d ee_position() const { return x.tail<3>(); }
};

// Solves F(x, L) + ee_force·(EE dofs) = 0. Without initial_x, from any start: every cable is
// solved as a fixed-ends chain (cable_chain.h) for the current EE position, and Newton with a line
// search moves the EE on the condensed (convex) problem; this converges also for heavily sagging
// cables (L > chord). With initial_x (ndof), a full Newton on the sparse FE system starts there
// (warm start) and falls back to the robust path if it fails. The result is polished by Newton on
// the FE residual itself. Throws InputError naming the cable, the element and the residual when
// an element is slack at the solution, the tangent is singular, or there is no convergence.
Equilibrium SolveEquilibrium(const FeModel& model, const Eigen::VectorXd& L,
                             const EquilibriumOptions& options = {},
                             const Eigen::VectorXd* initial_x = nullptr);

}  // namespace cdpm
