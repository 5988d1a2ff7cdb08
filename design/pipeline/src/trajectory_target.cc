#include "cdpm/design/trajectory_target.h"

#include "cdpm/runtime/input_error.h"

namespace cdpm {

NominalTarget TrajectoryTarget(const Trajectory& trajectory, double t, const RobotDescription& robot) {
  const TrajectoryPoint point = trajectory.Evaluate(t);
  NominalTarget target;
  target.position = point.position;
  target.acceleration = point.acceleration;
  if (robot.platform) {
    const OrientationPoint o = trajectory.EvaluateOrientation(t, robot.platform->orientation);
    target.rotation = o.rotation;
    target.angular_velocity = o.angular_velocity;
    target.angular_acceleration = o.angular_acceleration;
  }
  return target;
}

void CheckTrajectoryFitsRobot(const Trajectory& trajectory, const RobotDescription& robot,
                              const std::string& where) {
  if (trajectory.has_orientation() && !robot.platform) {
    throw InputError(where + ".orientation: the robot has a point-mass EE (version 1), which has no "
                             "orientation to follow; an orientation needs a rigid platform (robot version 2)");
  }
}

}  // namespace cdpm
