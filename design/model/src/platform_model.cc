#include "cdpm/design/platform_model.h"

#include <Eigen/Geometry>
#include <cmath>
#include <string>

#include "cdpm/runtime/demand.h"
#include "cdpm/runtime/input_error.h"

namespace cdpm {

PlatformModel::PlatformModel(RobotDescription robot) : robot_(std::move(robot)) {
  ValidateRobot(robot_);
  if (!robot_.platform) {
    throw InputError("robot: a platform model needs a rigid platform (robot file version 2)");
  }
  num_cables_ = robot_.num_cables();
  elements_per_cable_ = robot_.elements_per_cable;
  platform_dof_ = 3 * num_cables_ * (elements_per_cable_ - 1);
  num_dofs_ = platform_dof_ + 6;
}

int PlatformModel::NodeDof(int cable, int node) const {
  CDPM_DEMAND(cable >= 0 && cable < num_cables_ && node >= 0 && node <= elements_per_cable_);
  if (node == 0 || node == elements_per_cable_) return -1;
  return 3 * (cable * (elements_per_cable_ - 1) + node - 1);
}

Eigen::Vector3d PlatformModel::NodePosition(const PlatformState& q, int cable, int node) const {
  CDPM_DEMAND(q.nodes.size() == platform_dof_);
  if (node == 0) return robot_.anchors[cable];
  if (node == elements_per_cable_) return q.position + Lever(q, cable);
  return q.nodes.segment<3>(NodeDof(cable, node));
}

void PlatformModel::CheckLengths(const Eigen::VectorXd& L) const {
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

PlatformState PlatformModel::Retract(const PlatformState& q, const Eigen::VectorXd& delta) const {
  CDPM_DEMAND(delta.size() == num_dofs_ && q.nodes.size() == platform_dof_);
  PlatformState out;
  out.nodes = q.nodes + delta.head(platform_dof_);
  out.position = q.position + delta.segment<3>(platform_dof_);
  out.rotation = RotationFromVector(delta.segment<3>(platform_dof_ + 3)) * q.rotation;
  return out;
}

PlatformState PlatformModel::StraightState(const Eigen::Vector3d& position,
                                           const Eigen::Matrix3d& rotation) const {
  PlatformState q;
  q.position = position;
  q.rotation = rotation;
  q.nodes.resize(platform_dof_);
  const int n = elements_per_cable_;
  for (int i = 0; i < num_cables_; ++i) {
    const Eigen::Vector3d a = anchor(i), b = position + rotation * robot_.platform->attachments[i];
    for (int k = 1; k < n; ++k) q.nodes.segment<3>(NodeDof(i, k)) = a + (b - a) * double(k) / n;
  }
  return q;
}

Eigen::Matrix3d CrossMatrix(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

Eigen::Vector3d RotationVector(const Eigen::Matrix3d& rotation) {
  const Eigen::AngleAxisd aa(rotation);
  return aa.angle() * aa.axis();
}

}  // namespace cdpm
