#pragma once
// The finite-element model of a CDPM with heavy cables and a rigid 6-DOF platform
// (docs/model.md §2, §9). Immutable once built from a version-2 robot.
//
// Dof order (PlatformModel::num_dofs() = 3·N·(n−1) + 6): cable 0 nodes 1..n−1, cable 1 nodes
// 1..n−1, … (3 each, x y z, FeModel's order), then the platform: Δp (3, the centre of mass G [m])
// and Δθ (3, a small rotation in the world frame [rad], R = exp([Δθ]×) R*). Node 0 of every cable is
// its anchor (fixed); node n is its attachment point a_i = p + R b_i, carried by the platform.
// The rotation is not a vector coordinate: a configuration is a PlatformState, and increments are
// applied with Retract (the Lie-group update of SO(3)).
#include <Eigen/Core>
#include <Eigen/Geometry>  // cross products of the levers

#include "cdpm/runtime/robot_description.h"

namespace cdpm {

// A configuration of a platform robot.
struct PlatformState {
  Eigen::VectorXd nodes;                                   // interior nodes, 3·N·(n−1) [m]
  Eigen::Vector3d position = Eigen::Vector3d::Zero();      // p: G in the world frame [m]
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // R: body frame → world frame
};

class PlatformModel final {
 public:
  // Validates the robot (ValidateRobot); throws InputError naming the field, and for a robot
  // without a platform (version 1: FeModel is its model).
  explicit PlatformModel(RobotDescription robot);

  const RobotDescription& robot() const { return robot_; }
  const RigidPlatform& platform() const { return *robot_.platform; }
  int num_cables() const { return num_cables_; }                 // N
  int elements_per_cable() const { return elements_per_cable_; }  // n
  int num_dofs() const { return num_dofs_; }                     // 3·N·(n−1) + 6
  int num_node_dofs() const { return platform_dof_; }            // 3·N·(n−1)
  int platform_dof() const { return platform_dof_; }             // index of Δp_x; Δθ at +3
  // x dof of interior node `node` (1..n−1) of `cable`; −1 for node 0 (the anchor) and n (the
  // attachment point, a function of the platform's pose).
  int NodeDof(int cable, int node) const;
  // Position [m] of a node: the anchor (node 0), an interior node, or the attachment (node n).
  Eigen::Vector3d NodePosition(const PlatformState& q, int cable, int node) const;
  // r_i = R b_i [m], world frame, from G to the attachment of `cable`.
  Eigen::Vector3d Lever(const PlatformState& q, int cable) const {
    return q.rotation * robot_.platform->attachments[cable];
  }
  // R I_G Rᵀ [kg m²]: the platform's inertia about G in the world frame, symmetric to the bit.
  Eigen::Matrix3d WorldInertia(const Eigen::Matrix3d& rotation) const {
    const Eigen::Matrix3d I = rotation * robot_.platform->inertia * rotation.transpose();
    return 0.5 * (I + I.transpose());
  }

  const Eigen::Vector3d& anchor(int cable) const { return robot_.anchors[cable]; }
  double axial_stiffness(int cable) const { return robot_.cables[cable].axial_stiffness; }  // EA [N]
  double mass_per_length(int cable) const { return robot_.cables[cable].mass_per_length; }  // ρ [kg/m]
  double gravity() const { return robot_.gravity; }      // g [m/s²] along −z
  double platform_mass() const { return robot_.ee_mass; }  // m [kg]
  double ElementLength(const Eigen::VectorXd& L, int cable) const {  // l_i = L_i / n [m]
    return L[cable] / elements_per_cable_;
  }
  // Throws InputError unless L has N finite positive entries.
  void CheckLengths(const Eigen::VectorXd& L) const;

  // q ⊕ δ, δ: ndof: nodes + δ_nodes, p + δp, exp([δθ]×) R.
  PlatformState Retract(const PlatformState& q, const Eigen::VectorXd& delta) const;
  // The platform at (p, R) with every cable's interior nodes on its straight chord.
  PlatformState StraightState(const Eigen::Vector3d& position, const Eigen::Matrix3d& rotation) const;

 private:
  RobotDescription robot_;
  int num_cables_ = 0;
  int elements_per_cable_ = 0;
  int num_dofs_ = 0;
  int platform_dof_ = 0;
};

// [v]×: the cross-product matrix, [v]× w = v × w.
Eigen::Matrix3d CrossMatrix(const Eigen::Vector3d& v);
// The rotation vector of R (the log of SO(3)), angle in [0, π] [rad].
Eigen::Vector3d RotationVector(const Eigen::Matrix3d& rotation);

}  // namespace cdpm
