#pragma once
// The schedule controller the simulated machine runs (simulation.h), behind one interface: a
// time schedule stepped at s = t, or a workspace schedule stepped at the commanded position and
// acceleration of the trajectory at t (docs/model.md §10). Both go through the runtime's public
// controllers, exactly as a machine runs them.
#include <Eigen/Core>
#include <memory>

#include "cdpm/design/trajectory.h"
#include "cdpm/runtime/gain_schedule.h"
#include "cdpm/runtime/workspace_schedule.h"
#include "fe_dynamics.h"

namespace cdpm::detail {

class ScheduleControl {
 public:
  virtual ~ScheduleControl() = default;
  // The command at time t from the measured EE-end tensions, anchor-end tensions and winch
  // offsets ΔL (N each) and the EE velocity (3, world frame [m/s]; a platform's twist [v_G; ω], 6); a schedule whose sensor set
  // (ScheduleSensors) lacks the anchor tensions or the velocity does not read them.
  virtual void Step(double t, const Eigen::VectorXd& tensions, const Eigen::VectorXd& anchor_tensions,
                    const Eigen::VectorXd& ee_velocity, const Eigen::VectorXd& offsets,
                    Eigen::VectorXd& command) = 0;
};

// s = t through cdpm::runtime::VibrationController. ee_velocity_size: the entries the plant's EE
// velocity has (3: a point mass; 6: a platform's twist [v_G; ω]); throws InputError when the
// schedule's ee-velocity sensor reads another size.
std::unique_ptr<ScheduleControl> MakeTimeScheduleControl(const GainSchedule& schedule,
                                                         int ee_velocity_size);
// p_cmd = p(t), a_cmd = p̈(t) through cdpm::runtime::WorkspaceVibrationController.
// `trajectory` must outlive it.
std::unique_ptr<ScheduleControl> MakeWorkspaceControl(const WorkspaceSchedule& schedule,
                                                      const Trajectory& trajectory);

// L_nom(t) = L₀(p(t)) + L_a(p(t)) p̈(t) of the workspace schedule (docs/model.md §10). Both
// arguments must outlive it.
std::unique_ptr<LengthProgram> MakeWorkspaceLengths(const WorkspaceSchedule& schedule,
                                                    const Trajectory& trajectory);

// Samples p(t) on [0, duration] (every `interval` seconds and at the end) before a run and throws
// InputError naming the first sample outside the schedule's box, or in a cell without a feasible
// node, with its time and position.
void CheckTrajectoryInRegion(const WorkspaceSchedule& schedule, const Trajectory& trajectory,
                             double duration, double interval);

}  // namespace cdpm::detail
