// The C API over GainSchedule, Evaluate and VibrationController. No exception crosses it.
#include "cdpm/runtime/cdpm_runtime.h"

#include <algorithm>
#include <cstring>
#include <exception>
#include <string>

#include "cdpm/runtime/gain_schedule.h"
#include "cdpm/runtime/schedule_interpolator.h"
#include "cdpm/runtime/vibration_controller.h"
#include "cdpm/runtime/workspace_schedule.h"

struct cdpm_schedule {
  explicit cdpm_schedule(cdpm::GainSchedule s)
      : schedule(std::move(s)), workspace(schedule), evaluation(schedule) {}
  cdpm::GainSchedule schedule;
  cdpm::ScheduleWorkspace workspace;
  cdpm::ScheduleEvaluation evaluation;
};

struct cdpm_controller {
  cdpm::VibrationController controller;
};

struct cdpm_workspace_schedule {
  explicit cdpm_workspace_schedule(cdpm::WorkspaceSchedule s) : schedule(std::move(s)), evaluation(schedule) {}
  cdpm::WorkspaceSchedule schedule;
  cdpm::WorkspaceEvaluation evaluation;
};

struct cdpm_workspace_controller {
  cdpm::WorkspaceVibrationController controller;
};

namespace {

static_assert(static_cast<int>(cdpm::ScheduleRange::kInside) == CDPM_RANGE_INSIDE &&
              static_cast<int>(cdpm::ScheduleRange::kClampedBelow) == CDPM_RANGE_CLAMPED_BELOW &&
              static_cast<int>(cdpm::ScheduleRange::kClampedAbove) == CDPM_RANGE_CLAMPED_ABOVE &&
              static_cast<int>(cdpm::ScheduleRange::kNotFinite) == CDPM_RANGE_NOT_FINITE);

void WriteError(const char* message, char* error, std::size_t error_size) {
  if (error == nullptr || error_size == 0) return;
  const std::size_t length = std::min(std::strlen(message), error_size - 1);
  std::memcpy(error, message, length);
  error[length] = '\0';
}

int SensorBits(const cdpm::ScheduleSensors& sensors) {
  return (sensors.anchor_tension ? CDPM_SENSOR_ANCHOR_TENSION : 0) |
         (sensors.ee_velocity ? CDPM_SENSOR_EE_VELOCITY : 0);
}

// Both workspace steps of the C API: the anchor-tension Step when with_sensors.
int WorkspaceStep(cdpm_workspace_controller* c, const double* p_cmd, const double* a_cmd,
                  const double* measured_tensions, const double* anchor_tensions, bool with_sensors,
                  const double* length_offsets, double* command, double* nominal_lengths,
                  cdpm_workspace_step_status* status) {
  if (c == nullptr || p_cmd == nullptr || measured_tensions == nullptr || command == nullptr) return -1;
  const int n = c->controller.num_cables();
  const bool rate = c->controller.schedule().actuator() == cdpm::ActuatorKind::kRate;
  if (rate && length_offsets == nullptr) return -1;
  const Eigen::Vector3d p(p_cmd[0], p_cmd[1], p_cmd[2]);
  const Eigen::Vector3d a = a_cmd ? Eigen::Vector3d(a_cmd[0], a_cmd[1], a_cmd[2]) : Eigen::Vector3d::Zero();
  const Eigen::Map<const Eigen::VectorXd> tensions(measured_tensions, n);
  const Eigen::Map<const Eigen::VectorXd> offsets(length_offsets, length_offsets ? n : 0);
  const Eigen::Map<const Eigen::VectorXd> anchor(anchor_tensions, anchor_tensions ? n : 0);
  Eigen::Map<Eigen::VectorXd> out(command, n);
  const cdpm::WorkspaceControllerStatus result = with_sensors ? c->controller.Step(p, a, tensions, anchor, offsets, out)
                                                              : c->controller.Step(p, a, tensions, offsets, out);
  if (nominal_lengths != nullptr) {
    const cdpm::WorkspaceEvaluation& e = c->controller.last_evaluation();
    for (int i = 0; i < n; ++i) nominal_lengths[i] = e.lengths[i];
  }
  if (status != nullptr) {
    status->status = result.status;
    status->clamped = result.clamped ? 1 : 0;
    status->infeasible_cell = result.infeasible_cell ? 1 : 0;
    status->inputs_finite = result.inputs_finite ? 1 : 0;
    status->num_saturated = result.num_saturated;
  }
  return result.measurements_missing ? -2 : 0;
}

// Runs `make`, turning any exception into NULL and a message.
template <typename T, typename Make>
T* Create(Make make, char* error, std::size_t error_size) {
  try {
    T* created = make();
    WriteError("", error, error_size);
    return created;
  } catch (const std::exception& e) {
    WriteError(e.what(), error, error_size);
  } catch (...) {
    WriteError("unknown error", error, error_size);
  }
  return nullptr;
}

// A controller handle of type Handle over a schedule handle's schedule, with the command limits.
template <typename Handle, typename Controller, typename ScheduleHandle>
Handle* CreateController(const ScheduleHandle* schedule, const char* function, double command_min,
                         double command_max, char* error, std::size_t error_size) {
  if (schedule == nullptr) {
    WriteError((std::string(function) + ": schedule is NULL").c_str(), error, error_size);
    return nullptr;
  }
  return Create<Handle>(
      [&] {
        cdpm::ControllerOptions options;
        options.command_min = command_min;
        options.command_max = command_max;
        return new Handle{Controller(schedule->schedule, options)};
      },
      error, error_size);
}

}  // namespace

extern "C" {

const char* cdpm_runtime_version(void) { return CDPM_RUNTIME_VERSION; }

cdpm_schedule* cdpm_schedule_load(const char* path, char* error, size_t error_size) {
  if (path == nullptr) {
    WriteError("cdpm_schedule_load: path is NULL", error, error_size);
    return nullptr;
  }
  return Create<cdpm_schedule>([&] { return new cdpm_schedule(cdpm::LoadGainSchedule(path)); },
                               error, error_size);
}

cdpm_schedule* cdpm_schedule_parse(const char* text, size_t length, char* error, size_t error_size) {
  if (text == nullptr) {
    WriteError("cdpm_schedule_parse: text is NULL", error, error_size);
    return nullptr;
  }
  return Create<cdpm_schedule>(
      [&] { return new cdpm_schedule(cdpm::ParseGainSchedule(std::string(text, length))); }, error,
      error_size);
}

void cdpm_schedule_destroy(cdpm_schedule* schedule) { delete schedule; }

int cdpm_schedule_num_cables(const cdpm_schedule* s) { return s ? s->schedule.num_cables() : 0; }
int cdpm_schedule_num_samples(const cdpm_schedule* s) { return s ? s->schedule.num_samples() : 0; }
int cdpm_schedule_actuator(const cdpm_schedule* s) {
  return s && s->schedule.actuator() == cdpm::ActuatorKind::kLength ? CDPM_ACTUATOR_LENGTH
                                                                     : CDPM_ACTUATOR_RATE;
}
int cdpm_schedule_sensors(const cdpm_schedule* s) { return s ? SensorBits(s->schedule.sensors()) : 0; }
int cdpm_schedule_ee_velocity_size(const cdpm_schedule* s) { return s ? s->schedule.ee_velocity_size() : 0; }
int cdpm_schedule_periodic(const cdpm_schedule* s) { return s && s->schedule.periodic() ? 1 : 0; }
double cdpm_schedule_s_min(const cdpm_schedule* s) { return s ? s->schedule.s_min() : 0.0; }
double cdpm_schedule_s_max(const cdpm_schedule* s) { return s ? s->schedule.s_max() : 0.0; }
double cdpm_schedule_winch_lag(const cdpm_schedule* s) { return s ? s->schedule.data().winch_lag : 0.0; }
const char* cdpm_schedule_fingerprint(const cdpm_schedule* s) {
  return s ? s->schedule.fingerprint().c_str() : "";
}

int cdpm_schedule_evaluate(cdpm_schedule* s, double at, double* K_T, double* K_L, double* lengths,
                           double* tensions_ref) {
  if (s == nullptr) return -1;
  cdpm::Evaluate(s->schedule, at, &s->workspace, &s->evaluation);
  const cdpm::ScheduleEvaluation& e = s->evaluation;
  const int n = s->schedule.num_cables();
  if (K_T != nullptr) {
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) K_T[i * n + j] = e.K_T(i, j);
    }
  }
  for (int i = 0; i < n; ++i) {
    if (K_L != nullptr) K_L[i] = e.K_L[i];
    if (lengths != nullptr) lengths[i] = e.lengths[i];
    if (tensions_ref != nullptr) tensions_ref[i] = e.tensions_ref[i];
  }
  return static_cast<int>(e.range);
}

cdpm_controller* cdpm_controller_create(const cdpm_schedule* schedule, double command_min,
                                        double command_max, char* error, size_t error_size) {
  return CreateController<cdpm_controller, cdpm::VibrationController>(
      schedule, "cdpm_controller_create", command_min, command_max, error, error_size);
}

void cdpm_controller_destroy(cdpm_controller* controller) { delete controller; }

int cdpm_controller_step(cdpm_controller* c, double s, const double* measured_tensions,
                         const double* length_offsets, double* command, cdpm_step_status* status) {
  if (c == nullptr || measured_tensions == nullptr || command == nullptr) return -1;
  const int n = c->controller.num_cables();
  const bool rate = c->controller.schedule().actuator() == cdpm::ActuatorKind::kRate;
  if (rate && length_offsets == nullptr) return -1;
  const Eigen::Map<const Eigen::VectorXd> tensions(measured_tensions, n);
  const Eigen::Map<const Eigen::VectorXd> offsets(length_offsets, length_offsets ? n : 0);
  Eigen::Map<Eigen::VectorXd> out(command, n);
  const cdpm::ControllerStatus result = c->controller.Step(s, tensions, offsets, out);
  if (status != nullptr) {
    status->range = static_cast<int>(result.range);
    status->clamped = result.clamped ? 1 : 0;
    status->inputs_finite = result.inputs_finite ? 1 : 0;
    status->num_saturated = result.num_saturated;
  }
  return result.measurements_missing ? -2 : 0;
}

int cdpm_controller_step_sensors(cdpm_controller* c, double s, const double* measured_tensions,
                                 const double* anchor_tensions, const double* ee_velocity,
                                 const double* length_offsets, double* command, cdpm_step_status* status) {
  if (c == nullptr || measured_tensions == nullptr || command == nullptr) return -1;
  const int n = c->controller.num_cables();
  const bool rate = c->controller.schedule().actuator() == cdpm::ActuatorKind::kRate;
  if (rate && length_offsets == nullptr) return -1;
  const Eigen::Map<const Eigen::VectorXd> tensions(measured_tensions, n);
  const Eigen::Map<const Eigen::VectorXd> anchor(anchor_tensions, anchor_tensions ? n : 0);
  const int e = c->controller.schedule().ee_velocity_size();  // 3, or a platform's 6
  const Eigen::Map<const Eigen::VectorXd> velocity(ee_velocity, ee_velocity && e > 0 ? e : 0);
  const Eigen::Map<const Eigen::VectorXd> offsets(length_offsets, length_offsets ? n : 0);
  Eigen::Map<Eigen::VectorXd> out(command, n);
  const cdpm::ControllerStatus result = c->controller.Step(s, tensions, anchor, velocity, offsets, out);
  if (status != nullptr) {
    status->range = static_cast<int>(result.range);
    status->clamped = result.clamped ? 1 : 0;
    status->inputs_finite = result.inputs_finite ? 1 : 0;
    status->num_saturated = result.num_saturated;
  }
  return result.measurements_missing ? -2 : 0;
}

cdpm_workspace_schedule* cdpm_workspace_schedule_load(const char* path, char* error, size_t error_size) {
  if (path == nullptr) {
    WriteError("cdpm_workspace_schedule_load: path is NULL", error, error_size);
    return nullptr;
  }
  return Create<cdpm_workspace_schedule>(
      [&] { return new cdpm_workspace_schedule(cdpm::LoadWorkspaceSchedule(path)); }, error, error_size);
}

cdpm_workspace_schedule* cdpm_workspace_schedule_parse(const char* text, size_t length, char* error,
                                                       size_t error_size) {
  if (text == nullptr) {
    WriteError("cdpm_workspace_schedule_parse: text is NULL", error, error_size);
    return nullptr;
  }
  return Create<cdpm_workspace_schedule>(
      [&] { return new cdpm_workspace_schedule(cdpm::ParseWorkspaceSchedule(std::string(text, length))); },
      error, error_size);
}

void cdpm_workspace_schedule_destroy(cdpm_workspace_schedule* schedule) { delete schedule; }

int cdpm_workspace_schedule_num_cables(const cdpm_workspace_schedule* s) {
  return s ? s->schedule.num_cables() : 0;
}
int cdpm_workspace_schedule_num_nodes(const cdpm_workspace_schedule* s) {
  return s ? s->schedule.num_nodes() : 0;
}
int cdpm_workspace_schedule_sensors(const cdpm_workspace_schedule* s) {
  return s ? SensorBits(s->schedule.sensors()) : 0;
}

int cdpm_workspace_schedule_actuator(const cdpm_workspace_schedule* s) {
  return s && s->schedule.actuator() == cdpm::ActuatorKind::kLength ? CDPM_ACTUATOR_LENGTH
                                                                     : CDPM_ACTUATOR_RATE;
}

int cdpm_workspace_schedule_box(const cdpm_workspace_schedule* s, double* box_min, double* box_max) {
  if (s == nullptr || box_min == nullptr || box_max == nullptr) return -1;
  for (int d = 0; d < 3; ++d) {
    box_min[d] = s->schedule.box_min()[d];
    box_max[d] = s->schedule.box_max()[d];
  }
  return 0;
}

int cdpm_workspace_schedule_evaluate(cdpm_workspace_schedule* s, const double* p_cmd, const double* a_cmd,
                                     double* K_T, double* K_L, double* lengths, double* tensions_ref) {
  if (s == nullptr || p_cmd == nullptr) return -1;
  const Eigen::Vector3d p(p_cmd[0], p_cmd[1], p_cmd[2]);
  const Eigen::Vector3d a = a_cmd ? Eigen::Vector3d(a_cmd[0], a_cmd[1], a_cmd[2]) : Eigen::Vector3d::Zero();
  cdpm::EvaluateWorkspace(s->schedule, p, a, &s->evaluation);
  const cdpm::WorkspaceEvaluation& e = s->evaluation;
  const int n = s->schedule.num_cables();
  if (K_T != nullptr) {
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) K_T[i * n + j] = e.K_T(i, j);
    }
  }
  for (int i = 0; i < n; ++i) {
    if (K_L != nullptr) K_L[i] = e.K_L[i];
    if (lengths != nullptr) lengths[i] = e.lengths[i];
    if (tensions_ref != nullptr) tensions_ref[i] = e.tensions_ref[i];
  }
  return static_cast<int>(e.status);
}

cdpm_workspace_controller* cdpm_workspace_controller_create(const cdpm_workspace_schedule* schedule,
                                                            double command_min, double command_max,
                                                            char* error, size_t error_size) {
  return CreateController<cdpm_workspace_controller, cdpm::WorkspaceVibrationController>(
      schedule, "cdpm_workspace_controller_create", command_min, command_max, error, error_size);
}

void cdpm_workspace_controller_destroy(cdpm_workspace_controller* controller) { delete controller; }

int cdpm_workspace_controller_step(cdpm_workspace_controller* c, const double* p_cmd, const double* a_cmd,
                                   const double* measured_tensions, const double* length_offsets,
                                   double* command, double* nominal_lengths,
                                   cdpm_workspace_step_status* status) {
  return WorkspaceStep(c, p_cmd, a_cmd, measured_tensions, nullptr, false, length_offsets, command,
                       nominal_lengths, status);
}

int cdpm_workspace_controller_step_sensors(cdpm_workspace_controller* c, const double* p_cmd,
                                           const double* a_cmd, const double* measured_tensions,
                                           const double* anchor_tensions, const double* length_offsets,
                                           double* command, double* nominal_lengths,
                                           cdpm_workspace_step_status* status) {
  return WorkspaceStep(c, p_cmd, a_cmd, measured_tensions, anchor_tensions, true, length_offsets, command,
                       nominal_lengths, status);
}

}  // extern "C"
