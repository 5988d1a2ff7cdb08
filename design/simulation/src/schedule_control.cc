#include "schedule_control.h"

#include <cmath>
#include <string>

#include "cdpm/runtime/demand.h"
#include "cdpm/runtime/input_error.h"
#include "cdpm/runtime/vibration_controller.h"
#include "json/json_field.h"

namespace cdpm::detail {
namespace {

class TimeScheduleControl final : public ScheduleControl {
 public:
  explicit TimeScheduleControl(const GainSchedule& schedule) : controller_(schedule) {}
  void CheckEeVelocitySize(int size) const { controller_.CheckEeVelocitySize(size, "simulate"); }
  void Step(double t, const Eigen::VectorXd& tensions, const Eigen::VectorXd& anchor_tensions,
            const Eigen::VectorXd& ee_velocity, const Eigen::VectorXd& offsets,
            Eigen::VectorXd& command) override {
    if (!controller_.schedule().sensors().extended()) {
      controller_.Step(t, tensions, offsets, command);  // the paper's law, exactly as before
      return;
    }
    const ControllerStatus status =
        controller_.Step(t, tensions, anchor_tensions, ee_velocity, offsets, command);
    CDPM_DEMAND(!status.measurements_missing);  // every measurement is given above
  }

 private:
  VibrationController controller_;
};

class WorkspaceControl final : public ScheduleControl {
 public:
  WorkspaceControl(const WorkspaceSchedule& schedule, const Trajectory& trajectory)
      : controller_(schedule), trajectory_(trajectory) {}
  void Step(double t, const Eigen::VectorXd& tensions, const Eigen::VectorXd& anchor_tensions,
            const Eigen::VectorXd& /*ee_velocity*/, const Eigen::VectorXd& offsets,
            Eigen::VectorXd& command) override {
    const TrajectoryPoint point = trajectory_.Evaluate(t);
    if (!controller_.schedule().sensors().extended()) {
      controller_.Step(point.position, point.acceleration, tensions, offsets, command);  // as before
      return;
    }
    const WorkspaceControllerStatus status =
        controller_.Step(point.position, point.acceleration, tensions, anchor_tensions, offsets, command);
    CDPM_DEMAND(!status.measurements_missing);  // every measurement is given above
  }

 private:
  WorkspaceVibrationController controller_;
  const Trajectory& trajectory_;
};

class WorkspaceLengths final : public LengthProgram {
 public:
  WorkspaceLengths(const WorkspaceSchedule& schedule, const Trajectory& trajectory)
      : schedule_(schedule), trajectory_(trajectory), evaluation_(schedule) {}
  void Lengths(double t, Eigen::VectorXd* L) override {
    const TrajectoryPoint point = trajectory_.Evaluate(t);
    EvaluateWorkspace(schedule_, point.position, point.acceleration, &evaluation_, kWorkspaceLengths);
    *L = evaluation_.lengths;
  }

 private:
  const WorkspaceSchedule& schedule_;
  const Trajectory& trajectory_;
  WorkspaceEvaluation evaluation_;
};

std::string Point(const Eigen::Vector3d& p) {
  return "(" + ShortestDouble(p.x()) + ", " + ShortestDouble(p.y()) + ", " + ShortestDouble(p.z()) + ") m";
}

}  // namespace

std::unique_ptr<ScheduleControl> MakeTimeScheduleControl(const GainSchedule& schedule,
                                                         int ee_velocity_size) {
  auto control = std::make_unique<TimeScheduleControl>(schedule);
  control->CheckEeVelocitySize(ee_velocity_size);
  return control;
}

std::unique_ptr<ScheduleControl> MakeWorkspaceControl(const WorkspaceSchedule& schedule,
                                                      const Trajectory& trajectory) {
  return std::make_unique<WorkspaceControl>(schedule, trajectory);
}

std::unique_ptr<LengthProgram> MakeWorkspaceLengths(const WorkspaceSchedule& schedule,
                                                    const Trajectory& trajectory) {
  return std::make_unique<WorkspaceLengths>(schedule, trajectory);
}

void CheckTrajectoryInRegion(const WorkspaceSchedule& schedule, const Trajectory& trajectory,
                             double duration, double interval) {
  const Eigen::Vector3d lo = schedule.box_min(), hi = schedule.box_max();
  // A relative tolerance for points on the boundary (a line ending on a face).
  const double slack = 1e-9 * std::max(1.0, (hi - lo).maxCoeff());
  const long samples = std::max(1L, static_cast<long>(std::ceil(duration / interval - 1e-9)));
  WorkspaceEvaluation evaluation(schedule);
  for (long j = 0; j <= samples; ++j) {
    const double t = j == samples ? duration : j * interval;
    const TrajectoryPoint point = trajectory.Evaluate(t);
    const Eigen::Vector3d& p = point.position;
    if (!p.allFinite() || (p.array() < lo.array() - slack).any() || (p.array() > hi.array() + slack).any()) {
      throw InputError("simulation: the trajectory leaves the workspace schedule's region [" +
                       ShortestDouble(lo.x()) + ", " + ShortestDouble(hi.x()) + "] x [" + ShortestDouble(lo.y()) +
                       ", " + ShortestDouble(hi.y()) + "] x [" + ShortestDouble(lo.z()) + ", " +
                       ShortestDouble(hi.z()) + "] m: first at t = " + ShortestDouble(t) + " s, p = " + Point(p));
    }
    EvaluateWorkspace(schedule, p, point.acceleration, &evaluation, kWorkspaceGains);
    if ((evaluation.status & kWorkspaceNoFeasibleCorner) != 0) {
      throw InputError("simulation: the trajectory enters a cell of the workspace schedule without a feasible "
                       "node: first at t = " + ShortestDouble(t) + " s, p = " + Point(p));
    }
  }
}

}  // namespace cdpm::detail
