// The seed's controller through the schedule pipeline, and fixed-gain schedules (paper_controller.h).
#include "cdpm/design/schedule_synthesis.h"
#include "cdpm/design/paper_controller.h"
#include "cdpm/runtime/input_error.h"
#include "json/json_field.h"

namespace cdpm {

GainSchedule DesignPaperController(const RobotDescription& robot, const Trajectory& trajectory,
                                   IkMethod ik, int samples) {
  DesignOptions options;
  options.samples = samples;
  options.ik = ik;
  options.actuator.kind = ActuatorKind::kLength;
  options.actuator.winch_lag = 0.0;
  ScheduleDesign design = DesignSchedule(robot, trajectory, options);
  if (!design.ok()) {
    std::string list;
    for (const std::string& f : design.failures) list += (list.empty() ? "" : "; ") + f;
    throw InputError("the length synthesis of the paper controller failed (" +
                     std::to_string(design.failures.size()) + " failures): " + list);
  }
  return GainSchedule::FromData(std::move(design.schedule));
}

GainSchedule ConstantGainSchedule(const RobotDescription& robot, const Trajectory& trajectory,
                                  IkMethod ik, ActuatorKind actuator, double winch_lag,
                                  const Eigen::MatrixXd& K_T, const Eigen::VectorXd& K_L,
                                  int samples) {
  const FeModel model(robot);
  ScheduleData data;
  data.robot = robot;
  data.actuator = actuator;
  data.winch_lag = winch_lag;
  data.periodic = trajectory.periodic();
  data.s_min = 0.0;
  data.s_max = trajectory.duration();
  data.interpolation = Interpolation::kPchip;
  data.provenance.goal = "constant-gain";
  data.provenance.solver = "none";
  data.provenance.elements_per_cable = robot.elements_per_cable;
  data.provenance.extras["ik"] = IkMethodName(ik);
  const Equilibrium* warm = nullptr;
  Equilibrium previous;
  for (double s : SampleTimes(trajectory, samples)) {
    const TrajectoryPoint point = trajectory.Evaluate(s);
    try {
      previous = SolveInverseKinematics(model, point.position, point.acceleration, ik, warm);
    } catch (const InputError& e) {
      throw InputError("trajectory at t = " + detail::ShortestDouble(s) + " s: " + e.what());
    }
    warm = &previous;
    ScheduleSample sample;
    sample.s = s;
    sample.ee_position = previous.ee_position();
    sample.lengths = previous.L;
    sample.tensions_ref = previous.tension_ee_end;
    sample.K_T = K_T;
    sample.K_L = K_L;
    data.samples.push_back(std::move(sample));
  }
  return GainSchedule::FromData(std::move(data));
}

}  // namespace cdpm
