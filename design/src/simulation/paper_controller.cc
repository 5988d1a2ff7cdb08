// The seed's controller through the schedule pipeline (simulation.h).
#include "cdpm/design/schedule_synthesis.h"
#include "cdpm/design/simulation.h"
#include "cdpm/runtime/input_error.h"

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
    throw InputError("the length synthesis of the paper controller failed: " + list);
  }
  return GainSchedule::FromData(std::move(design.schedule));
}

}  // namespace cdpm
