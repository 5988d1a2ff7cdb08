// The seed's controller through the schedule pipeline, and fixed-gain schedules (paper_controller.h).
#include "cdpm/design/paper_controller.h"
#include "cdpm/design/nominal_point.h"

#include "cdpm/design/number_format.h"
#include "cdpm/design/schedule_synthesis.h"
#include "cdpm/runtime/input_error.h"
#include "design_record.h"

namespace cdpm {
namespace {

bool IsDiagonal(const Eigen::MatrixXd& m) {
  for (Eigen::Index j = 0; j < m.cols(); ++j) {
    for (Eigen::Index i = 0; i < m.rows(); ++i) {
      if (i != j && m(i, j) != 0.0) return false;
    }
  }
  return true;
}

}  // namespace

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
  // No synthesis: no target is claimed (zero damping and decay floors); the EE modes are those
  // of the synthesis' default participation, and the bound is the synthesis' default.
  SynthesisOptions targets;
  targets.damping_target = 0.0;
  targets.decay_min = 0.0;
  data.design = detail::MakeDesignRecord(trajectory, ik, samples, data.provenance.goal,
                                         IsDiagonal(K_T) ? GainStructure::kDiagonal : GainStructure::kFull,
                                         targets, "none");
  const Equilibrium* warm = nullptr;
  Equilibrium previous;
  for (double s : SampleTimes(trajectory, samples)) {
    const TrajectoryPoint point = trajectory.Evaluate(s);
    const std::string label = "trajectory at t = " + FormatShortest(s) + " s";
    try {
      previous = SolveInverseKinematics(model, point.position, point.acceleration, ik, warm);
    } catch (const InputError& e) {
      throw InputError(label + ": " + e.what());
    }
    CheckTensionLimits(model, previous, label);  // the same limits as every designed schedule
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
