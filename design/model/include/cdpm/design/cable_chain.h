#pragma once
// One cable of n two-node elements between two FIXED points (anchor = node 0, end = node n),
// under its own weight: the building block of the statics and of the sag-compensated IK (with the
// EE held at p the cables decouple), and of the closed-form physics tests (strings, catenaries).
//
// The equilibrium is solved in the force formulation of the exact chain: with lumped nodal
// weights w_k = ρ·l·g (k = 1..n−1), the element tension vectors are τ_k = τ_n − Σ_{j=k}^{n−1} w_j ẑ
// and the end point is E(τ_n) = A + Σ_k l·(1 + |τ_k|/EA)·τ_k/|τ_k|. E is the gradient of a strictly
// convex function (the complementary energy), so the 3-unknown Newton iteration on E(τ_n) = B with
// a line search converges from any start; the result satisfies the FE equilibrium F = 0 of every
// interior node to round-off.
#include <Eigen/Core>

#include "cdpm/runtime/robot_description.h"

namespace cdpm {

struct CableSpec {
  double axial_stiffness = 0.0;  // EA [N]
  double mass_per_length = 0.0;  // ρ [kg/m]
  int elements = 1;              // n
  double gravity = 9.81;         // g [m/s²] along −z
};

struct CableChain {
  Eigen::Matrix3Xd nodes;             // 3 × (n+1) [m]: column 0 = anchor, column n = end
  Eigen::Matrix3Xd element_tension;   // 3 × n: τ_k = T_k·e_k [N], e_k from node k−1 to node k
  Eigen::Vector3d force_on_end;       // force of the cable on the end node, −τ_n [N] (without
                                      // the end node's own weight share ρ·l/2·g)
  Eigen::Vector3d force_on_anchor;    // force of the cable on the anchor node, +τ_1 [N]
  Eigen::Matrix3d end_stiffness;      // −∂force_on_end/∂(end point), 3 × 3 SPD [N/m]
  Eigen::Vector3d dforce_on_end_dlength;  // ∂force_on_end/∂L at a fixed end point [N/m]
  int iterations = 0;
  double tension_ee_end() const { return element_tension.col(element_tension.cols() - 1).norm(); }
  double tension_anchor_end() const { return element_tension.col(0).norm(); }
};

// Equilibrium of a cable of unstressed length L [m] from `anchor` to `end` [m]. tension_guess:
// optional start for τ_n [N]. Throws InputError when it has no taut solution (a massless cable
// at least as long as its chord) or the iteration fails.
CableChain SolveCableChain(const Eigen::Vector3d& anchor, const Eigen::Vector3d& end, double L,
                           const CableSpec& spec, const Eigen::Vector3d* tension_guess = nullptr);

// The chain's interior nodes (3·(n−1) coordinates, node 1 first) at the given node positions
// (3 × (n+1)): K = −∂F/∂x_interior [N/m] and the mass matrix [kg] (lumped or consistent).
Eigen::MatrixXd CableChainInteriorStiffness(const Eigen::Matrix3Xd& nodes, double L,
                                            const CableSpec& spec);
Eigen::MatrixXd CableChainInteriorMass(double L, const CableSpec& spec, MassModel mass_model);
// FE forces on the interior nodes (elastic + weight), 3·(n−1) [N]: zero at an equilibrium.
Eigen::VectorXd CableChainInteriorForces(const Eigen::Matrix3Xd& nodes, double L,
                                         const CableSpec& spec);

}  // namespace cdpm
