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
  const double* measured = measured_tensions.data();
  const double* offsets = length_offsets.data();
  bool finite = std::isfinite(s);
  for (int i = 0; i < n; ++i) finite &= std::isfinite(measured[i]) & (!rate || std::isfinite(offsets[i]));
  status.inputs_finite = finite;
  if (!status.inputs_finite) {
    // A broken sensor or clock: command nothing rather than something computed from NaN.
    command.setZero();
    status.range = std::isfinite(s) ? ScheduleRange::kInside : ScheduleRange::kNotFinite;
    status.clamped = !std::isfinite(s);
    return status;
  }
  Evaluate(schedule_, s, &workspace_, &evaluation_, kScheduleGains | kScheduleTensions);
  last_s_ = s;
  evaluation_complete_ = false;
  status.range = evaluation_.range;
  status.clamped = evaluation_.clamped;
  // Plain loops over the N entries (N is small: Eigen's general product costs more than the sum).
  double* delta = delta_tension_.data();
  const double* reference = evaluation_.tensions_ref.data();
  for (int j = 0; j < n; ++j) delta[j] = measured[j] - reference[j];
  const double* k_t = evaluation_.K_T.data();  // column-major
  const double* k_l = evaluation_.K_L.data();
  for (int i = 0; i < n; ++i) {
    double sum = 0.0;
    for (int j = 0; j < n; ++j) sum += k_t[j * n + i] * delta[j];
    double u = -sum;
    if (rate) u -= k_l[i] * offsets[i];
    const double limited = std::clamp(u, options_.command_min, options_.command_max);
    status.num_saturated += limited != u;
    command[i] = limited;
  }
  return status;
}

const ScheduleEvaluation& VibrationController::last_evaluation() const noexcept {
  if (!evaluation_complete_) {
    Evaluate(schedule_, last_s_, &workspace_, &evaluation_, kScheduleLengths | kScheduleEePosition);
    evaluation_complete_ = true;
  }
  return evaluation_;
}

}  // namespace cdpm
