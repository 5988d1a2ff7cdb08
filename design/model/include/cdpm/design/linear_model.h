#pragma once
// The linearisation of the FE model about an equilibrium (x*, L*), docs/model.md §4:
//   M Δẍ + C_d Δẋ + K Δx = B ΔL,      y = ΔT_ee = C Δx + D ΔL,
// with ndof free coordinates (interior nodes of every cable, then the EE) and N cables.
// Shared contract of the model (which fills it) and the synthesis and validation (which read it).
#include <Eigen/Core>

namespace cdpm {

struct LinearModel {
  Eigen::MatrixXd mass;         // M: ndof × ndof [kg], symmetric positive definite
  Eigen::MatrixXd damping;      // C_d = α M + β K: ndof × ndof [N s/m]
  Eigen::MatrixXd stiffness;    // K = −∂F/∂x: ndof × ndof [N/m], symmetric
  Eigen::MatrixXd input;        // B = ∂F/∂L: ndof × N [N/m] (one column per cable)
  Eigen::MatrixXd output;       // C = ∂T_ee/∂x: N × ndof [N/m], row i: last element of cable i
  Eigen::VectorXd feedthrough;  // diagonal of D = ∂T_ee/∂L: N [N/m], D_ii = −EA·Lc/(l_i²·n)
  // The anchor-end tensions (a load cell at the winch; the first element of every cable), for the
  // sensor sets that measure them (sensor_outputs.h): ∂T_anchor/∂x N × ndof [N/m] and the diagonal
  // of ∂T_anchor/∂L, N [N/m]. Empty in a model built without them.
  Eigen::MatrixXd anchor_output;
  Eigen::VectorXd anchor_feedthrough;
  // Weight m_j of every coordinate in the EE participation (model.md §6): the lumped nodal mass
  // (for a consistent mass matrix, its row sums, which equal the lumped masses). ndof [kg].
  Eigen::VectorXd participation_weight;
  int ee_dof = -1;  // index of the EE's x coordinate; y and z follow

  int num_dofs() const { return static_cast<int>(mass.rows()); }
  int num_cables() const { return static_cast<int>(input.cols()); }
};

}  // namespace cdpm
