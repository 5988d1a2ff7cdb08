#include "cdpm/design/simulation.h"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <utility>

#include "cdpm/design/parallel_for.h"
#include "cdpm/runtime/demand.h"
#include "cdpm/runtime/input_error.h"
#include "cdpm/runtime/vibration_controller.h"
#include "ee_disturbance.h"
#include "fe_dynamics.h"
#include "json/json_field.h"
#include "nominal_lengths.h"
#include "schedule_control.h"
#include "simulation_integrator.h"
#include "simulated_dynamics.h"
#include "simulation_recorder.h"
#include "winch.h"

namespace cdpm {

const char* IntegratorKindName(IntegratorKind kind) {
  return kind == IntegratorKind::kGeneralizedAlpha ? "generalized-alpha" : "rk4";
}
const char* StartStateName(StartState start) {
  return start == StartState::kRest ? "rest" : "moving";
}
const char* ControllerKindName(ControllerKind kind) {
  switch (kind) {
    case ControllerKind::kNone: return "none";
    case ControllerKind::kPaper: return "paper";
    case ControllerKind::kSchedule: return "schedule";
  }
  return "?";
}

namespace {
// Every status with its name: the one table both directions read.
constexpr std::pair<SimulationStatus, const char*> kSimulationStatusNames[] = {
    {SimulationStatus::kCompleted, "completed"},
    {SimulationStatus::kNewtonFailure, "newton-failure"},
    {SimulationStatus::kNonFinite, "non-finite"},
    {SimulationStatus::kDiverged, "diverged"},
};
}  // namespace

const char* SimulationStatusName(SimulationStatus status) {
  for (const auto& [value, name] : kSimulationStatusNames) {
    if (value == status) return name;
  }
  return "?";
}
SimulationStatus SimulationStatusFromName(const std::string& name) {
  std::string known;
  for (const auto& [value, text] : kSimulationStatusNames) {
    if (name == text) return value;
    known += (known.empty() ? "" : ", ") + std::string(text);
  }
  throw InputError("simulation status '" + name + "': must be one of " + known);
}

namespace {

std::string Num(double x) { return detail::ShortestDouble(x); }

double ThreadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

void Require(bool ok, const std::string& field, double value, const std::string& rule) {
  if (!ok) throw InputError("simulation." + field + " = " + Num(value) + ": " + rule);
}

}  // namespace

void SimulationOptions::Validate() const {
  Require(std::isfinite(duration) && duration >= 0, "duration", duration, "must be >= 0 (0: the trajectory's duration)");
  Require(std::isfinite(control_rate) && control_rate > 0, "control_rate", control_rate, "must be > 0 [Hz]");
  Require(steps_per_control_period >= 1, "steps_per_control_period", steps_per_control_period, "must be >= 1");
  Require(rho_inf >= 0 && rho_inf <= 1, "rho_inf", rho_inf, "must be in [0, 1]");
  Require(rk4_step_safety > 0 && rk4_step_safety <= 1, "rk4_step_safety", rk4_step_safety, "must be in (0, 1]");
  Require(std::isfinite(winch_lag), "winch_lag", winch_lag, "must be finite (< 0: the schedule's)");
  Require(std::isfinite(ik_sample_interval) && ik_sample_interval > 0, "ik_sample_interval",
          ik_sample_interval, "must be > 0 [s]");
  Require(newton_max_iterations >= 1, "newton_max_iterations", newton_max_iterations, "must be >= 1");
  Require(max_step_halvings >= 0 && max_step_halvings <= 20, "max_step_halvings", max_step_halvings,
          "must be in [0, 20]");
  Require(std::isfinite(newton_tolerance) && newton_tolerance > 0, "newton_tolerance", newton_tolerance,
          "must be > 0 [m]");
  Require(std::isfinite(output_interval) && output_interval >= 0, "output_interval", output_interval,
          "must be >= 0 [s]");
  Require(disturbances.size() <= static_cast<std::size_t>(kDisturbanceLimits.max_disturbances), "disturbances",
          static_cast<double>(disturbances.size()),
          "at most " + std::to_string(kDisturbanceLimits.max_disturbances) + " disturbances");
  Require(twin_threads >= 1, "twin_threads", twin_threads, "must be >= 1");
}

namespace {

void CheckController(const SimulationController& controller, int num_cables) {
  if (controller.kind == ControllerKind::kNone) return;
  if (controller.workspace != nullptr) {
    if (controller.kind != ControllerKind::kSchedule || controller.schedule != nullptr) {
      throw InputError("simulation: a workspace schedule drives the 'schedule' controller alone");
    }
    if (controller.workspace->num_cables() != num_cables) {
      throw InputError("simulation: the schedule has " + std::to_string(controller.workspace->num_cables()) +
                       " cables, the robot " + std::to_string(num_cables));
    }
    return;
  }
  const GainSchedule* schedule = controller.schedule;
  if (schedule == nullptr) {
    throw InputError(std::string("simulation: controller '") + ControllerKindName(controller.kind) +
                     "' needs a gain schedule");
  }
  if (schedule->num_cables() != num_cables) {
    throw InputError("simulation: the schedule has " + std::to_string(schedule->num_cables()) +
                     " cables, the robot " + std::to_string(num_cables));
  }
  if (controller.kind == ControllerKind::kPaper && schedule->actuator() != ActuatorKind::kLength) {
    throw InputError("simulation: controller 'paper' needs a length-actuator schedule, got '" +
                     std::string(ActuatorKindName(schedule->actuator())) + "'");
  }
}

}  // namespace

namespace {

// One run with the disturbances of options (none for a twin). ee_track: nullptr, or the EE
// position at every control instant into its columns (sized here before the loop).
SimulationResult SimulateOnce(const detail::SimulatedPlant& plant, const Trajectory& trajectory,
                              const SimulationController& controller, const SimulationOptions& options,
                              const SimulationInitialState* initial_state, Eigen::Matrix3Xd* ee_track) {
  using Clock = std::chrono::steady_clock;
  const auto setup_start = Clock::now();
  options.Validate();
  const RobotDescription& robot = plant.robot();
  const int num_cables = robot.num_cables(), ndof = plant.num_dofs();
  const int n = robot.elements_per_cable;
  if (plant.is_platform() && options.integrator != IntegratorKind::kGeneralizedAlpha) {
    throw InputError(std::string("simulation.integrator = ") + IntegratorKindName(options.integrator) +
                     ": a rigid platform is simulated by generalized-alpha only (its rotation update on SO(3))");
  }
  CheckController(controller, num_cables);
  const GainSchedule* schedule = controller.schedule;
  const double duration = options.duration > 0 ? options.duration : trajectory.duration();
  if (!(duration > 0)) throw InputError("simulation.duration: the trajectory has no duration");
  const WorkspaceSchedule* workspace = controller.workspace;
  const ActuatorKind actuator = schedule    ? schedule->actuator()
                                : workspace ? workspace->actuator()
                                            : ActuatorKind::kRate;
  const double schedule_lag = schedule ? schedule->data().winch_lag : workspace ? workspace->data().winch_lag : 0.0;
  const double lag = options.winch_lag >= 0 ? options.winch_lag : schedule_lag;
  if (workspace) detail::CheckTrajectoryInRegion(*workspace, trajectory, duration, 1e-3);

  // Nominal lengths: the schedule's, or the IK's along the trajectory.
  std::unique_ptr<detail::LengthProgram> nominal;
  if (workspace) {
    nominal = detail::MakeWorkspaceLengths(*workspace, trajectory);
  } else if (controller.kind == ControllerKind::kSchedule) {
    nominal = detail::MakeScheduleLengths(*schedule);
  } else {
    nominal = plant.IkLengths(trajectory, options.ik, duration, options.ik_sample_interval);
  }

  const double control_period = 1.0 / options.control_rate;
  const long num_periods = std::max(1L, std::lround(duration * options.control_rate));
  const bool controlled = controller.kind != ControllerKind::kNone;
  detail::Winch winch(actuator, lag, num_cables);
  const detail::Winch* machine_winch = controlled ? &winch : nullptr;
  detail::MachineLengths lengths(nominal.get(), machine_winch, num_cables);
  const std::unique_ptr<detail::SimulatedDynamics> dynamics_owner = plant.MakeDynamics(&lengths);
  detail::SimulatedDynamics& dynamics = *dynamics_owner;
  const detail::EeDisturbance disturbance(options.disturbances, robot.ee_mass, robot.gravity, duration);
  if (!disturbance.empty()) dynamics.SetDisturbance(&disturbance);

  Eigen::VectorXd x0, v0 = Eigen::VectorXd::Zero(ndof);
  if (initial_state != nullptr) {
    CDPM_DEMAND(initial_state->x.size() == ndof && initial_state->v.size() == ndof);
    x0 = initial_state->x;
    v0 = initial_state->v;
    Eigen::VectorXd offset = Eigen::VectorXd::Zero(num_cables), rate = offset;
    if (initial_state->delta_length.size()) offset = initial_state->delta_length;
    if (initial_state->winch_rate.size()) rate = initial_state->winch_rate;
    CDPM_DEMAND(offset.size() == num_cables && rate.size() == num_cables);
    winch.SetInitial(offset, rate);
  } else {
    plant.QuasiStaticStart(trajectory, nominal.get(), options.start, &x0, &v0);
  }
  dynamics.AdoptInitialState(&x0);

  // Controller (through the runtime's public API, as a machine runs it). The EE velocity sensor
  // reads a point mass's velocity, or a platform's twist [v_G; ω] (world frame).
  const int ee_velocity_size = plant.is_platform() ? 6 : 3;
  std::unique_ptr<detail::ScheduleControl> vibration_controller;
  if (controlled) {
    vibration_controller = workspace ? detail::MakeWorkspaceControl(*workspace, trajectory)
                                     : detail::MakeTimeScheduleControl(*schedule, ee_velocity_size);
  }

  const std::unique_ptr<detail::SimulationIntegrator> integrator =
      detail::MakeSimulationIntegrator(options, &dynamics, x0, v0);
  const int substeps = integrator->Substeps(control_period, options.steps_per_control_period);
  const double h = control_period / substeps;

  SimulationResult result;
  SimulationSummary& summary = result.summary;
  summary.controller = ControllerKindName(controller.kind);
  summary.integrator = IntegratorKindName(options.integrator);
  summary.start = initial_state ? "given" : StartStateName(options.start);
  summary.ik = controller.kind == ControllerKind::kSchedule ? "schedule" : IkMethodName(options.ik);
  if (controlled) summary.actuator = actuator;
  summary.rho_inf = options.integrator == IntegratorKind::kGeneralizedAlpha ? options.rho_inf : 0.0;
  summary.control_rate_hz = options.control_rate;
  summary.elements_per_cable = n;
  summary.duration_s = num_periods * control_period;
  summary.time_step_s = h;
  summary.winch_lag_s = lag;
  detail::SimulationRecorder recorder(robot, dynamics, trajectory, nominal.get(), options, num_periods, &result);

  // Scratch (the loop below does not allocate).
  Eigen::VectorXd tension_ee(num_cables), offset(num_cables), rate(num_cables),
      command = Eigen::VectorXd::Zero(num_cables), previous_offset(num_cables),
      length_check(num_cables), tension_anchor(num_cables), ee_velocity(ee_velocity_size);
  const detail::SimulationRecorder::Instant now{integrator->x(), integrator->v(), tension_ee,
                                                dynamics.element_tensions(), offset, rate, command};

  // A control instant: the controller measures the EE-end tensions and the winch offsets and its
  // command is held from t on. `offset` and `rate` end as the winch state recorded at t: sampled
  // after the hold when `after_hold` and whenever the offsets jump (the rate is then the
  // difference quotient over the control period).
  // A winch command that drives an unstressed length to zero (or beyond any number) has left the
  // model's domain (docs/model.md §2): the run diverged, which is a status, not an internal error.
  auto lengths_valid = [&](double t) {
    lengths.Lengths(t, &length_check);
    for (int i = 0; i < num_cables; ++i) {
      if (std::isfinite(length_check[i]) && length_check[i] > 0.0) continue;
      result.status = SimulationStatus::kDiverged;
      result.message = "diverged at t = " + Num(t) + " s: the winch command drives cable " +
                       std::to_string(i) + "'s unstressed length to " + Num(length_check[i]) + " m";
      return false;
    }
    return true;
  };

  auto control_instant = [&](double t, bool after_hold) {
    detail::SampleWinch(machine_winch, t, &offset, &rate);
    previous_offset = offset;
    tension_ee = dynamics.element_tensions().col(n - 1);
    const bool jumps = controlled && winch.jumps();
    if (controlled) {
      // The extra sensors of a schedule's set (ScheduleSensors): the anchor-end tension (each
      // cable's first element) and the EE velocity of the FE state.
      tension_anchor = dynamics.element_tensions().col(0);
      ee_velocity.head<3>() = dynamics.EeVelocity(integrator->v());
      if (ee_velocity_size == 6) ee_velocity.tail<3>() = dynamics.EeAngularVelocity(integrator->v());
      vibration_controller->Step(t, tension_ee, tension_anchor, ee_velocity, offset, command);
      winch.Hold(t, command);
      if (!lengths_valid(t)) return;
      // The offsets step to the command now: the integrator's stored force must see them.
      if (jumps) integrator->ForcingJumped();
    }
    if (after_hold || jumps) detail::SampleWinch(machine_winch, t, &offset, &rate);
    if (jumps) rate = (offset - previous_offset) * options.control_rate;
  };

  recorder.TrackTensions(dynamics.element_tensions(), true);
  control_instant(0.0, false);
  recorder.Record(0.0, now);
  if (ee_track) {
    ee_track->setConstant(3, num_periods + 1, NAN);
    ee_track->col(0) = dynamics.EePosition(integrator->x());
  }
  summary.setup_time_s = std::chrono::duration<double>(Clock::now() - setup_start).count();

  const auto loop_start = Clock::now();
  const double loop_cpu_start = ThreadCpuSeconds();
  for (long period = 0; period < num_periods && result.status == SimulationStatus::kCompleted; ++period) {
    const double t0 = period * control_period;
    for (int sub = 0; sub < substeps; ++sub) {
      const double t_end = t0 + (sub + 1) * h;
      if (!lengths_valid(t_end)) break;
      result.status = integrator->Step(t_end, h, &summary, &result.message);
      if (result.status != SimulationStatus::kCompleted) break;
      ++summary.steps;
      if (!recorder.TrackTensions(dynamics.element_tensions(), false)) {
        result.status = SimulationStatus::kDiverged;
        result.message = "diverged at t = " + Num(t_end) + " s: an element tension exceeds " +
                         Num(recorder.diverged_tension()) + " N (try a smaller step or rho_inf)";
        break;
      }
    }
    if (result.status != SimulationStatus::kCompleted) break;
    const double t1 = (period + 1) * control_period;
    result.time_reached = t1;
    control_instant(t1, true);
    recorder.Record(t1, now);
    if (ee_track) ee_track->col(period + 1) = dynamics.EePosition(integrator->x());
  }
  summary.wall_time_s = std::chrono::duration<double>(Clock::now() - loop_start).count();
  summary.loop_cpu_time_s = ThreadCpuSeconds() - loop_cpu_start;
  recorder.Finish();
  return result;
}

// The vibration caused (SimulationSummary::caused_*) from the EE tracks of the disturbed run and
// its twin, at the control instants k / control_rate.
void SummarizeCausedVibration(const Eigen::Matrix3Xd& disturbed, const Eigen::Matrix3Xd& twin,
                              double window_start, const SimulationOptions& options, SimulationResult* result) {
  SimulationSummary& summary = result->summary;
  const double rate = options.control_rate;
  const long first = std::min<long>(static_cast<long>(std::ceil(window_start * rate - 1e-9)), disturbed.cols() - 1);
  long end = first;  // one past the last instant both runs reached
  while (end < disturbed.cols() && disturbed.col(end).allFinite() && twin.col(end).allFinite()) ++end;
  summary.disturbance_window_start_s = window_start;
  summary.disturbance_window_end_s = (end - 1) / rate;
  summary.caused_settled.assign(3, true);
  // Settled: within 5 % of the peak of its final value over the window's last second (its last
  // tenth if shorter). The final value is 0 (the twin's motion), or with a payload step the mean
  // over that tail (the new static deflection).
  const double window = (end - 1) / rate - window_start;
  const double quiet_tail = std::min(1.0, 0.1 * window);
  const long tail_first = std::max(first, end - 1 - std::lround(quiet_tail * rate));
  bool has_payload = false;
  for (const Disturbance& d : options.disturbances) has_payload = has_payload || d.kind == DisturbanceKind::kPayload;
  Eigen::Vector3d final_value = Eigen::Vector3d::Zero();
  if (has_payload && end > tail_first) {
    for (long k = tail_first; k < end; ++k) final_value += disturbed.col(k) - twin.col(k);
    final_value /= static_cast<double>(end - tail_first);
  }
  Eigen::Vector3d settle_peak = Eigen::Vector3d::Zero();
  for (long k = first; k < end; ++k) {
    settle_peak = settle_peak.cwiseMax((disturbed.col(k) - twin.col(k) - final_value).cwiseAbs());
  }
  const double largest_peak = settle_peak.maxCoeff();
  for (int axis = 0; axis < 3; ++axis) {
    double sum_sq = 0.0, peak = 0.0;
    for (long k = first; k < end; ++k) {
      const double e = disturbed(axis, k) - twin(axis, k);
      sum_sq += e * e;
      peak = std::max(peak, std::abs(e));
    }
    long last_above = -1;
    for (long k = first; k < end; ++k) {
      if (std::abs(disturbed(axis, k) - twin(axis, k) - final_value[axis]) > 0.05 * settle_peak[axis]) last_above = k;
    }
    summary.caused_rms_mm[axis] = end > first ? 1e3 * std::sqrt(sum_sq / (end - first)) : 0.0;
    summary.caused_peak_mm[axis] = 1e3 * peak;
    // An axis the disturbances do not excite (peak below 1e-6 of the largest axis' peak: rounding)
    // has settling time 0.
    if (settle_peak[axis] <= 1e-6 * largest_peak) last_above = -1;
    summary.caused_settling_time_s[axis] = last_above < 0 ? 0.0 : last_above / rate - window_start;
    summary.caused_settled[axis] = summary.caused_settling_time_s[axis] <= window - quiet_tail;
  }
  SimulationSeries& series = result->series;
  if (series.time.empty()) return;
  series.caused.resize(3, static_cast<Eigen::Index>(series.time.size()));
  for (std::size_t j = 0; j < series.time.size(); ++j) {
    const long k = std::lround(series.time[j] * rate);
    series.caused.col(j) = k < end ? Eigen::Vector3d(disturbed.col(k) - twin.col(k))
                                   : Eigen::Vector3d::Constant(NAN);
  }
}

}  // namespace

namespace {

SimulationResult SimulatePlant(const detail::SimulatedPlant& plant, const Trajectory& trajectory,
                               const SimulationController& controller, const SimulationOptions& options,
                               const SimulationInitialState* initial_state) {
  if (options.disturbances.empty()) return SimulateOnce(plant, trajectory, controller, options, initial_state, nullptr);
  options.Validate();
  // The disturbed run and its undisturbed twin, independent (each builds its own controller).
  SimulationOptions twin_options = options;
  twin_options.disturbances.clear();
  twin_options.record_series = false;
  SimulationResult results[2];
  Eigen::Matrix3Xd tracks[2];
  detail::ParallelFor(2, options.twin_threads, [&](int i) {
    results[i] = SimulateOnce(plant, trajectory, controller, i == 0 ? options : twin_options, initial_state,
                              &tracks[i]);
  });
  SimulationResult& result = results[0];
  SimulationSummary& summary = result.summary;
  for (const Disturbance& d : options.disturbances) summary.disturbances.push_back(d.spec);
  summary.twin_status = results[1].status;
  summary.twin_message = results[1].message;
  summary.twin_factorizations = results[1].summary.factorizations;
  const detail::EeDisturbance disturbance(options.disturbances, plant.robot().ee_mass, plant.robot().gravity, 0.0);
  SummarizeCausedVibration(tracks[0], tracks[1], disturbance.first_start(), options, &result);
  return std::move(result);
}

}  // namespace

SimulationResult Simulate(const FeModel& model, const Trajectory& trajectory,
                          const SimulationController& controller, const SimulationOptions& options,
                          const SimulationInitialState* initial_state) {
  return SimulatePlant(*detail::MakePointMassPlant(model), trajectory, controller, options, initial_state);
}

SimulationResult Simulate(const PlatformModel& model, const Trajectory& trajectory,
                          const SimulationController& controller, const SimulationOptions& options,
                          const SimulationInitialState* initial_state) {
  return SimulatePlant(*detail::MakePlatformPlant(model), trajectory, controller, options, initial_state);
}

}  // namespace cdpm
