#include "cdpm/design/fe_model.h"

#include <cmath>
#include <string>

#include "cdpm/runtime/demand.h"
#include "cdpm/runtime/input_error.h"

namespace cdpm {

FeModel::FeModel(RobotDescription robot) : robot_(std::move(robot)) {
  ValidateRobot(robot_);
  // The point-mass model only; a version-2 robot is PlatformModel's (platform_model.h).
  if (robot_.platform) {
    throw InputError("robot.platform: rigid platforms are not supported here in this version (point-mass robots only)");
  }
  num_cables_ = robot_.num_cables();
  elements_per_cable_ = robot_.elements_per_cable;
  ee_dof_ = 3 * num_cables_ * (elements_per_cable_ - 1);
  num_dofs_ = ee_dof_ + 3;
}

int FeModel::NodeDof(int cable, int node) const {
  CDPM_DEMAND(cable >= 0 && cable < num_cables_ && node >= 0 && node <= elements_per_cable_);
  if (node == 0) return -1;
  if (node == elements_per_cable_) return ee_dof_;
  return 3 * (cable * (elements_per_cable_ - 1) + node - 1);
}

Eigen::Vector3d FeModel::NodePosition(const Eigen::VectorXd& x, int cable, int node) const {
  CDPM_DEMAND(x.size() == num_dofs_);
  const int dof = NodeDof(cable, node);
  return dof < 0 ? robot_.anchors[cable] : Eigen::Vector3d(x.segment<3>(dof));
}

void FeModel::CheckLengths(const Eigen::VectorXd& L) const {
  if (L.size() != num_cables_) {
    throw InputError("unstressed lengths: expected " + std::to_string(num_cables_) +
                     " entries (one per cable), got " + std::to_string(L.size()));
  }
  for (int i = 0; i < num_cables_; ++i) {
    if (!std::isfinite(L[i]) || L[i] <= 0) {
      throw InputError("unstressed length of cable " + std::to_string(i) +
                       ": expected a positive number, got " + std::to_string(L[i]));
    }
  }
}

}  // namespace cdpm
