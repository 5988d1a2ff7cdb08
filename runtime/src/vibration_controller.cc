#include "cdpm/runtime/vibration_controller.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "cdpm/runtime/demand.h"
#include "cdpm/runtime/input_error.h"
#include "control_law.h"
#include "json/json_field.h"

namespace cdpm {

using detail::AllFinite;
using detail::ApplyExtendedLaw;
using detail::ApplySaturatedLaw;
using detail::ExtraInputs;
using detail::LawInputs;

namespace {

// A broken sensor or clock: command nothing rather than something computed from NaN.
ControllerStatus CommandNothing(double s, Eigen::Ref<Eigen::VectorXd> command, ControllerStatus status) noexcept {
  command.setZero();
  status.range = std::isfinite(s) ? ScheduleRange::kInside : ScheduleRange::kNotFinite;
  status.clamped = !std::isfinite(s);
  return status;
}

}  // namespace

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
      delta_tension_(schedule_.num_cables()),
      delta_anchor_(schedule_.sensors().anchor_tension ? schedule_.num_cables() : 0) {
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
  if (schedule_.sensors().extended()) {
    // The law needs measurements this overload does not take: command nothing.
    command.setZero();
    status.measurements_missing = true;
    return status;
  }
  const double* measured = measured_tensions.data();
  const double* offsets = length_offsets.data();
  bool finite = std::isfinite(s);
  for (int i = 0; i < n; ++i) finite &= std::isfinite(measured[i]) & (!rate || std::isfinite(offsets[i]));
  status.inputs_finite = finite;
  if (!finite) return CommandNothing(s, command, status);
  EvaluateLaw(s, &status);
  const LawInputs law{evaluation_.K_T.data(), evaluation_.K_L.data(), evaluation_.tensions_ref.data(),
                      measured,         rate ? offsets : nullptr,  options_.command_min,
                      options_.command_max};
  status.num_saturated = ApplySaturatedLaw(law, n, delta_tension_.data(), command.data());
  return status;
}

void VibrationController::CheckEeVelocitySize(int size, const std::string& where) const {
  const int e = schedule_.ee_velocity_size();
  if (e == 0 || size == e) return;
  throw InputError(where + ": the schedule's ee-velocity sensor measures " + std::to_string(e) +
                   (e == 6 ? " entries (a rigid platform's twist v_G x y z, ω x y z)" : " entries (x y z)") +
                   ", got " + std::to_string(size));
}

ControllerStatus VibrationController::Step(double s,
                                           const Eigen::Ref<const Eigen::VectorXd>& measured_tensions,
                                           const Eigen::Ref<const Eigen::VectorXd>& anchor_tensions,
                                           const Eigen::Ref<const Eigen::VectorXd>& ee_velocity,
                                           const Eigen::Ref<const Eigen::VectorXd>& length_offsets,
                                           Eigen::Ref<Eigen::VectorXd> command) noexcept {
  const ScheduleSensors& sensors = schedule_.sensors();
  if (!sensors.extended()) return Step(s, measured_tensions, length_offsets, command);
  const int n = schedule_.num_cables();
  const bool rate = schedule_.actuator() == ActuatorKind::kRate;
  CDPM_DEMAND(measured_tensions.size() == n && command.size() == n &&
              (length_offsets.size() == n || (!rate && length_offsets.size() == 0)) &&
              (anchor_tensions.size() == n || anchor_tensions.size() == 0));
  ControllerStatus status;
  // The EE velocity must have the schedule's width (3, or a platform's 6-entry twist): another
  // size is a missing measurement, not a read past the caller's vector.
  const int e = schedule_.ee_velocity_size();
  if ((sensors.anchor_tension && anchor_tensions.size() == 0) ||
      (sensors.ee_velocity && ee_velocity.size() != e)) {
    command.setZero();
    status.measurements_missing = true;
    return status;
  }
  bool finite = std::isfinite(s) && AllFinite(measured_tensions) && (!rate || AllFinite(length_offsets));
  if (sensors.anchor_tension) finite &= AllFinite(anchor_tensions);
  if (sensors.ee_velocity) finite &= AllFinite(ee_velocity);
  status.inputs_finite = finite;
  if (!finite) return CommandNothing(s, command, status);
  EvaluateLaw(s, &status);
  const LawInputs law{evaluation_.K_T.data(), evaluation_.K_L.data(), evaluation_.tensions_ref.data(),
                      measured_tensions.data(), rate ? length_offsets.data() : nullptr,
                      options_.command_min, options_.command_max};
  const ExtraInputs extra{sensors.anchor_tension ? evaluation_.K_A.data() : nullptr,
                          evaluation_.anchor_tensions_ref.data(), anchor_tensions.data(),
                          sensors.ee_velocity ? evaluation_.K_V.data() : nullptr,
                          evaluation_.ee_velocity_ref.data(), ee_velocity.data(), e > 0 ? e : 3};
  status.num_saturated = ApplyExtendedLaw(law, extra, n, delta_tension_.data(), delta_anchor_.data(),
                                          command.data());
  return status;
}

void VibrationController::EvaluateLaw(double s, ControllerStatus* status) noexcept {
  Evaluate(schedule_, s, &workspace_, &evaluation_, kScheduleGains | kScheduleTensions);
  last_s_ = s;
  evaluation_complete_ = false;
  status->range = evaluation_.range;
  status->clamped = evaluation_.clamped;
}

const ScheduleEvaluation& VibrationController::last_evaluation() const noexcept {
  if (!evaluation_complete_) {
    Evaluate(schedule_, last_s_, &workspace_, &evaluation_, kScheduleLengths | kScheduleEePosition);
    evaluation_complete_ = true;
  }
  return evaluation_;
}

}  // namespace cdpm
