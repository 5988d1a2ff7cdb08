#include "cdpm/runtime/vibration_controller.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "cdpm/runtime/demand.h"
#include "cdpm/runtime/input_error.h"
#include "json/json_field.h"

namespace cdpm {

void ControllerOptions::Validate() const {
  using detail::ShortestDouble;
  if (std::isnan(command_min) || command_min == std::numeric_limits<double>::infinity()) {
    throw InputError("controller.command_min = " + ShortestDouble(command_min) +
                     ": must be a number below +inf");
  }
  if (!(command_max > command_min)) {
    throw InputError("controller.command_max = " + ShortestDouble(command_max) +
                     ": must be greater than command_min = " + ShortestDouble(command_min));
  }
}

VibrationController::VibrationController(GainSchedule schedule, ControllerOptions options)
    : schedule_(std::move(schedule)),
      options_(options),
      workspace_(schedule_),
      evaluation_(schedule_),
      delta_tension_(schedule_.num_cables()) {
  options_.Validate();
}

ControllerStatus VibrationController::Step(double s,
                                           const Eigen::Ref<const Eigen::VectorXd>& measured_tensions,
                                           const Eigen::Ref<const Eigen::VectorXd>& length_offsets,
                                           Eigen::Ref<Eigen::VectorXd> command) noexcept {
  const int n = schedule_.num_cables();
  const bool rate = schedule_.actuator() == ActuatorKind::kRate;
  CDPM_DEMAND(measured_tensions.size() == n && command.size() == n &&
              (length_offsets.size() == n || (!rate && length_offsets.size() == 0)));
  ControllerStatus status;
  status.inputs_finite = std::isfinite(s) && measured_tensions.allFinite() &&
                         (!rate || length_offsets.allFinite());
  if (!status.inputs_finite) {
    // A broken sensor or clock: command nothing rather than something computed from NaN.
    command.setZero();
    status.range = std::isfinite(s) ? ScheduleRange::kInside : ScheduleRange::kNotFinite;
    status.clamped = !std::isfinite(s);
    return status;
  }
  Evaluate(schedule_, s, &workspace_, &evaluation_);
  status.range = evaluation_.range;
  status.clamped = evaluation_.clamped;
  delta_tension_ = measured_tensions - evaluation_.tensions_ref;
  command.noalias() = -evaluation_.K_T * delta_tension_;
  if (rate) command -= evaluation_.K_L.cwiseProduct(length_offsets);
  for (int i = 0; i < n; ++i) {
    const double u = std::clamp(command[i], options_.command_min, options_.command_max);
    status.num_saturated += u != command[i];
    command[i] = u;
  }
  return status;
}

}  // namespace cdpm
