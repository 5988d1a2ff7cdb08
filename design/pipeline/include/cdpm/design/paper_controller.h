#pragma once
// The seed's controller and fixed-gain schedules, designed along a trajectory (docs/model.md §5).
// They live in the pipeline because they are schedules designed here; the simulation only takes
// a schedule (simulation.h) and never designs one.
#include <Eigen/Core>

#include "cdpm/design/actuator_model.h"
#include "cdpm/design/inverse_kinematics.h"
#include "cdpm/design/trajectory.h"
#include "cdpm/runtime/gain_schedule.h"
#include "cdpm/runtime/robot_description.h"

namespace cdpm {

// The seed's controller (`--controller paper`): the `length` synthesis of the schedule pipeline
// (schedule_synthesis.h: DesignSchedule with ActuatorKind::kLength, the given IK and sample count,
// everything else at its defaults) along the trajectory, as a schedule for SimulationController.
// Throws InputError as DesignSchedule does, and when the design reports failures (listing them).
GainSchedule DesignPaperController(const RobotDescription& robot, const Trajectory& trajectory,
                                   IkMethod ik = IkMethod::kSag, int samples = 40);

// A schedule along a trajectory with the same gains everywhere: at `samples` times (periodic:
// k·T/K, the end not repeated; else k·T/(K−1)) the nominal configuration of the IK with the EE's
// d'Alembert force (lengths, EE-end tensions, EE position), and K_T, K_L. For the seed's
// controller with a hand-set gain (`length`, K_T = g·I, K_L = 0), or a fixed-gain rate baseline.
// PCHIP interpolation. Throws InputError for an unreachable point or gains of the wrong size.
GainSchedule ConstantGainSchedule(const RobotDescription& robot, const Trajectory& trajectory,
                                  IkMethod ik, ActuatorKind actuator, double winch_lag,
                                  const Eigen::MatrixXd& K_T, const Eigen::VectorXd& K_L,
                                  int samples = 40);

}  // namespace cdpm
