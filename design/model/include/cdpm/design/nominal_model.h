#pragma once
// The model of either kind of robot for the code that goes from a desired EE motion to a nominal
// point (synthesis along a trajectory, validation): FeModel for a point-mass EE (robot version 1),
// PlatformModel for a rigid platform (version 2, docs/model.md §9). The point-mass path is
// ComputeNominalPoint itself, so its figures do not depend on this wrapper.
#include <Eigen/Core>
#include <optional>
#include <string>

#include "cdpm/design/nominal_point.h"
#include "cdpm/design/platform_model.h"

namespace cdpm {

// The desired EE motion at one instant, world frame. The rotation and its rates are a rigid
// platform's (R: body → world, ω, α: the inertial terms of model.md §9); a point mass ignores them.
struct NominalTarget {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();              // p (G for a platform) [m]
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();          // p̈ [m/s²]
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();          // R
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();      // ω [rad/s]
  Eigen::Vector3d angular_acceleration = Eigen::Vector3d::Zero();  // α [rad/s²]
};

class NominalModel final {
 public:
  // Validates the robot (FeModel's or PlatformModel's constructor).
  explicit NominalModel(const RobotDescription& robot);

  bool is_platform() const { return platform_.has_value(); }
  const RobotDescription& robot() const { return is_platform() ? platform_->robot() : fe_->robot(); }
  int num_cables() const { return robot().num_cables(); }
  int elements_per_cable() const { return robot().elements_per_cable; }
  const FeModel& point_mass() const { return *fe_; }      // only when !is_platform()
  const PlatformModel& platform() const { return *platform_; }  // only when is_platform()

  // The IK at the target (a platform's: SolvePlatformSagIk or SolvePlatformMasslessIk at the pose
  // with the inertial terms), the tension-limit check, the linearisation and `damping`; errors as
  // ComputeNominalPoint's, prefixed with `label`. `warm_start`: a neighbouring point of this model.
  NominalPoint Compute(const NominalTarget& target, IkMethod ik, const StructuralDamping& damping,
                       const std::string& label, const NominalPoint* warm_start = nullptr) const;

  // The equilibrium under the lengths L with the target's d'Alembert terms (the pose is free),
  // linearised with `damping`. A point mass starts from warm_start when given; a platform always
  // from the target's pose: L are meant to be (near) the IK's at that pose, so the solution is
  // within the model error of it, while a neighbour's pose is a trajectory step away (0.27 m on
  // cogiro's tour, where Newton from there failed at 2-4 points per variant), and the solver
  // re-shapes the cables from the pose anyway.
  NominalPoint AtLengths(const Eigen::VectorXd& L, const NominalTarget& target,
                         const StructuralDamping& damping, const NominalPoint* warm_start = nullptr) const;

 private:
  std::optional<FeModel> fe_;
  std::optional<PlatformModel> platform_;
};

}  // namespace cdpm
