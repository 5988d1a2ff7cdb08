#pragma once
// The desired EE motion of a trajectory at one time, as the nominal point's target
// (nominal_model.h): position and acceleration, and for a rigid platform the orientation with its
// angular velocity and acceleration (the trajectory's, or the robot's nominal orientation at rest).
// The one conversion that synthesis and validation share.
#include <string>

#include "cdpm/design/nominal_model.h"
#include "cdpm/design/trajectory.h"

namespace cdpm {

NominalTarget TrajectoryTarget(const Trajectory& trajectory, double t, const RobotDescription& robot);

// Throws InputError "<where>: ..." when the trajectory has an orientation and the robot is a
// point mass (version 1), which has none to follow.
void CheckTrajectoryFitsRobot(const Trajectory& trajectory, const RobotDescription& robot,
                              const std::string& where);

}  // namespace cdpm
