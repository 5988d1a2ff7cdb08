#pragma once
// The linearisation of the FE model about an equilibrium (x*, L*), docs/model.md §4:
//   M Δẍ + C_d Δẋ + K Δx = B ΔL,      y = ΔT_ee = C Δx + D ΔL,
// with ndof free coordinates (interior nodes of every cable, then the EE: 3 coordinates of a point
// mass, or the 6 of a rigid platform, [Δp; Δθ] with Δθ a small rotation in the world frame,
// docs/model.md §9) and N cables. Consumers that handle the end body as a block read ee_dof and
// ee_num_dofs; the matrices are the same kind for both.
// Shared contract of the model (which fills it) and the synthesis and validation (which read it).
#include <Eigen/Core>

namespace cdpm {

struct LinearModel {
  Eigen::MatrixXd mass;         // M: ndof × ndof [kg], symmetric positive definite
  Eigen::MatrixXd damping;      // C_d = α M + β K: ndof × ndof [N s/m]
  Eigen::MatrixXd stiffness;    // K = −∂F/∂x: ndof × ndof [N/m], symmetric (a platform's: to
                                // the equilibrium's residual moment, model.md §9)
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
  int ee_num_dofs = 3;  // 3: a point-mass EE; 6: a rigid platform ([Δp; Δθ] from ee_dof)
  // Rigid platform only (ee_num_dofs = 6), else empty: the kinetic-energy weight of the platform's
  // dofs in the EE participation, 6 × 6, the lumped platform block of model.md §9 [kg, kg m,
  // kg m²] (participation_weight is 0 on those dofs), and R I_G Rᵀ, 3 × 3 [kg m²], the rigid body's
  // rotational part about its centre of mass.
  Eigen::MatrixXd ee_weight;
  Eigen::MatrixXd ee_rotational_weight;

  int num_dofs() const { return static_cast<int>(mass.rows()); }
  int num_cables() const { return static_cast<int>(input.cols()); }
};

}  // namespace cdpm
