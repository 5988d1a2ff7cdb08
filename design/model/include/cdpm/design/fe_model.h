#pragma once
// The finite-element model of a point-mass CDPM with heavy cables (docs/model.md §1–2).
// Immutable once built from a robot; the dof map and per-cable data are derived here.
//
// Dof order: cable 0 nodes 1..n-1, cable 1 nodes 1..n-1, ..., then the EE (3 each, x y z):
// ndof = 3·(N·(n−1) + 1). Node 0 of every cable is its anchor (fixed), node n is the EE.
#include <Eigen/Core>

#include "cdpm/runtime/robot_description.h"

namespace cdpm {

class FeModel final {
 public:
  // Validates the robot (ValidateRobot); throws InputError naming the field, and for a robot with
  // a rigid platform (version 2: PlatformModel, platform_model.h, is its model).
  explicit FeModel(RobotDescription robot);

  const RobotDescription& robot() const { return robot_; }
  int num_cables() const { return num_cables_; }                 // N
  int elements_per_cable() const { return elements_per_cable_; }  // n
  int num_dofs() const { return num_dofs_; }                     // 3·(N·(n−1)+1)
  int ee_dof() const { return ee_dof_; }                         // 3·N·(n−1): x of the EE
  // x dof of node `node` of cable `cable`: nodes 1..n−1 are interior, node n is the EE
  // (returns ee_dof()), node 0 is the anchor (returns −1).
  int NodeDof(int cable, int node) const;
  // Position [m] of a node given the free coordinates x (ndof); node 0 is the anchor.
  Eigen::Vector3d NodePosition(const Eigen::VectorXd& x, int cable, int node) const;

  const Eigen::Vector3d& anchor(int cable) const { return robot_.anchors[cable]; }
  double axial_stiffness(int cable) const { return robot_.cables[cable].axial_stiffness; }  // EA [N]
  double mass_per_length(int cable) const { return robot_.cables[cable].mass_per_length; }  // ρ [kg/m]
  double gravity() const { return robot_.gravity; }  // g [m/s²] along −z
  // Unstressed element length l_i = L_i / n [m].
  double ElementLength(const Eigen::VectorXd& L, int cable) const {
    return L[cable] / elements_per_cable_;
  }
  // Throws InputError unless L has N finite positive entries.
  void CheckLengths(const Eigen::VectorXd& L) const;

 private:
  RobotDescription robot_;
  int num_cables_ = 0;
  int elements_per_cable_ = 0;
  int num_dofs_ = 0;
  int ee_dof_ = 0;
};

}  // namespace cdpm
