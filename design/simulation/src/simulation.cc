#include "cdpm/design/simulation.h"

#include <algorithm>
#include <Eigen/Geometry>
#include <chrono>
#include <filesystem>
#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cdpm/design/fe_forces.h"
#include "cdpm/design/static_equilibrium.h"
#include "cdpm/runtime/demand.h"
#include "cdpm/runtime/input_error.h"
#include "cdpm/runtime/schedule_interpolator.h"
#include "cdpm/runtime/vibration_controller.h"
#include "json/json_field.h"
#include "fe_dynamics.h"
#include "nominal_lengths.h"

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
const char* SimulationStatusName(SimulationStatus status) {
  switch (status) {
    case SimulationStatus::kCompleted: return "completed";
    case SimulationStatus::kNewtonFailure: return "newton-failure";
    case SimulationStatus::kNonFinite: return "non-finite";
    case SimulationStatus::kDiverged: return "diverged";
  }
  return "?";
}

namespace {

std::string Num(double x) { return detail::ShortestDouble(x); }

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
}

namespace {

using NominalLengths = detail::LengthProgram;

// The winch offsets ΔL(t) and rates ν(t) = ΔL̇ between two control instants, for a held command u
// (simulation.h): exact solution of the first-order lag.
class Winch final {
 public:
  Winch(ActuatorKind kind, double lag, int num_cables)
      : kind_(kind), lag_(lag), offset0_(Eigen::VectorXd::Zero(num_cables)),
        rate0_(Eigen::VectorXd::Zero(num_cables)), command_(Eigen::VectorXd::Zero(num_cables)) {}

  void SetInitial(const Eigen::VectorXd& offset, const Eigen::VectorXd& rate) {
    offset0_ = offset;
    rate0_ = rate;
  }
  // Holds `command` from time t on (the state is continued from the current hold).
  void Hold(double t, const Eigen::VectorXd& command) {
    for (int i = 0; i < command_.size(); ++i) {
      const double offset = Offset(t, i), rate = Rate(t, i);
      offset0_[i] = offset;
      rate0_[i] = rate;
    }
    t0_ = t;
    command_ = command;
    held_ = true;
  }
  // True when the offsets jump at the hold (length actuator without lag).
  bool jumps() const { return kind_ == ActuatorKind::kLength && lag_ == 0.0; }

  double Offset(double t, int i) const {
    if (!held_) return offset0_[i];
    const double dt = t - t0_, u = command_[i];
    if (kind_ == ActuatorKind::kRate) {
      if (lag_ == 0.0) return offset0_[i] + u * dt;
      return offset0_[i] + u * dt + (rate0_[i] - u) * lag_ * (1.0 - std::exp(-dt / lag_));
    }
    if (lag_ == 0.0) return u;
    return u + (offset0_[i] - u) * std::exp(-dt / lag_);
  }
  double Rate(double t, int i) const {
    if (!held_) return rate0_[i];
    const double dt = t - t0_, u = command_[i];
    if (kind_ == ActuatorKind::kRate) {
      if (lag_ == 0.0) return u;
      return u + (rate0_[i] - u) * std::exp(-dt / lag_);
    }
    if (lag_ == 0.0) return 0.0;  // steps; the simulation reports the difference quotient
    return -(offset0_[i] - u) / lag_ * std::exp(-dt / lag_);
  }
  const Eigen::VectorXd& command() const { return command_; }

 private:
  ActuatorKind kind_;
  double lag_;
  double t0_ = 0.0;
  bool held_ = false;
  Eigen::VectorXd offset0_, rate0_, command_;
};

class MachineLengths final : public detail::LengthProgram {
 public:
  MachineLengths(NominalLengths* nominal, const Winch* winch) : nominal_(nominal), winch_(winch) {}
  void Lengths(double t, Eigen::VectorXd* L) override {
    nominal_->Lengths(t, L);
    if (winch_ == nullptr) return;
    for (int i = 0; i < L->size(); ++i) (*L)[i] += winch_->Offset(t, i);
  }

 private:
  NominalLengths* nominal_;
  const Winch* winch_;
};

// Cable 1's midpoint minus its chord's midpoint, in (axial, lateral, normal) (simulation.h).
Eigen::Vector3d Cable1Midpoint(const FeModel& model, const Eigen::VectorXd& x) {
  const int n = model.elements_per_cable();
  const Eigen::Vector3d mid =
      n % 2 == 0 ? model.NodePosition(x, 0, n / 2)
                 : Eigen::Vector3d(0.5 * (model.NodePosition(x, 0, (n - 1) / 2) +
                                          model.NodePosition(x, 0, (n + 1) / 2)));
  const Eigen::Vector3d a = model.anchor(0), e = x.tail<3>();
  const Eigen::Vector3d axial = (e - a).normalized();
  Eigen::Vector3d lateral = Eigen::Vector3d::UnitZ().cross(axial);
  if (lateral.norm() < 1e-9) lateral = Eigen::Vector3d::UnitX();
  lateral.normalize();
  const Eigen::Vector3d normal = axial.cross(lateral);
  const Eigen::Vector3d d = mid - 0.5 * (a + e);
  return {d.dot(axial), d.dot(lateral), d.dot(normal)};
}

// Running statistics of one 3-vector signal.
struct AxisStats {
  Eigen::Vector3d max_abs = Eigen::Vector3d::Zero(), sum_abs = Eigen::Vector3d::Zero(),
                  sum_sq = Eigen::Vector3d::Zero();
  Eigen::Vector3d min = Eigen::Vector3d::Constant(INFINITY), max = Eigen::Vector3d::Constant(-INFINITY);
  long count = 0;
  void Add(const Eigen::Vector3d& e) {
    max_abs = max_abs.cwiseMax(e.cwiseAbs());
    sum_abs += e.cwiseAbs();
    sum_sq += e.cwiseAbs2();
    min = min.cwiseMin(e);
    max = max.cwiseMax(e);
    ++count;
  }
  Eigen::Vector3d mean_abs() const { return count ? Eigen::Vector3d(sum_abs / count) : Eigen::Vector3d::Zero(); }
  Eigen::Vector3d rms() const {
    return count ? Eigen::Vector3d((sum_sq / count).cwiseSqrt()) : Eigen::Vector3d::Zero();
  }
};

}  // namespace

SimulationResult Simulate(const FeModel& model, const Trajectory& trajectory,
                          const SimulationController& controller, const SimulationOptions& options,
                          const SimulationInitialState* initial_state) {
  using Clock = std::chrono::steady_clock;
  const auto setup_start = Clock::now();
  options.Validate();
  const int num_cables = model.num_cables(), ndof = model.num_dofs();
  const int n = model.elements_per_cable();
  const GainSchedule* schedule = controller.schedule;
  if (controller.kind != ControllerKind::kNone) {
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
  const double duration = options.duration > 0 ? options.duration : trajectory.duration();
  if (!(duration > 0)) throw InputError("simulation.duration: the trajectory has no duration");
  const ActuatorKind actuator = schedule ? schedule->actuator() : ActuatorKind::kRate;
  const double lag = options.winch_lag >= 0 ? options.winch_lag : (schedule ? schedule->data().winch_lag : 0.0);

  // Nominal lengths: the schedule's, or the IK's along the trajectory.
  std::unique_ptr<NominalLengths> nominal;
  if (controller.kind == ControllerKind::kSchedule) {
    nominal = detail::MakeScheduleLengths(*schedule);
  } else {
    nominal = detail::MakeIkLengths(model, trajectory, options.ik, duration, options.ik_sample_interval);
  }

  // Control and integration steps.
  const double control_period = 1.0 / options.control_rate;
  const long num_periods = std::max(1L, std::lround(duration * options.control_rate));
  Winch winch(actuator, lag, num_cables);
  const bool controlled = controller.kind != ControllerKind::kNone;
  MachineLengths lengths(nominal.get(), controlled ? &winch : nullptr);
  detail::FeDynamics dynamics(model, &lengths);

  // Initial state.
  Eigen::VectorXd x0, v0 = Eigen::VectorXd::Zero(ndof);
  Eigen::VectorXd L(num_cables);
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
    // Quasi-static state under L_nom(t) with the d'Alembert force −m·p̈(t) on the EE (at rest: 0).
    auto quasi_static = [&](double t, const Eigen::VectorXd* warm, bool moving) {
      nominal->Lengths(t, &L);
      EquilibriumOptions eq;
      if (moving) eq.ee_force = -model.robot().ee_mass * trajectory.Evaluate(t).acceleration;
      return SolveEquilibrium(model, L, eq, warm).x;
    };
    x0 = quasi_static(0.0, nullptr, options.start == StartState::kMoving);
    if (options.start == StartState::kMoving) {
      const double dt = 1e-3;  // one-sided second-order difference: error O(dt²·x''')
      const Eigen::VectorXd x1 = quasi_static(dt, &x0, true), x2 = quasi_static(2 * dt, &x1, true);
      v0 = (-3.0 * x0 + 4.0 * x1 - x2) / (2.0 * dt);
    }
  }

  // Controller (through the runtime's public API, as a machine runs it).
  std::unique_ptr<VibrationController> vibration_controller;
  if (controlled) vibration_controller = std::make_unique<VibrationController>(*schedule);

  // Integrator and its step.
  GeneralizedAlphaIntegrator* ga = nullptr;
  Rk4Integrator* rk4 = nullptr;
  std::unique_ptr<GeneralizedAlphaIntegrator> ga_owner;
  std::unique_ptr<Rk4Integrator> rk4_owner;
  int substeps = options.steps_per_control_period;
  if (options.integrator == IntegratorKind::kGeneralizedAlpha) {
    ga_owner = std::make_unique<GeneralizedAlphaIntegrator>(&dynamics, options.rho_inf,
                                                            options.newton_max_iterations,
                                                            options.newton_tolerance);
    ga = ga_owner.get();
    ga->Initialize(0.0, x0, v0);
  } else {
    rk4_owner = std::make_unique<Rk4Integrator>(&dynamics);
    rk4 = rk4_owner.get();
    rk4->Initialize(0.0, x0, v0);
    // The highest frequency is at the stiffest state; the bound at the start times 1.5 covers the
    // tension changes of a run (checked: the step stays stable, or the run reports non-finite).
    const double omega_max = 1.5 * rk4->MaxFrequencyBound();
    const double h_stable = options.rk4_step_safety * 2.78 / omega_max;
    substeps = std::max(substeps, static_cast<int>(std::ceil(control_period / h_stable)));
  }
  const double h = control_period / substeps;

  SimulationResult result;
  SimulationSummary& summary = result.summary;
  summary.controller = ControllerKindName(controller.kind);
  summary.integrator = IntegratorKindName(options.integrator);
  summary.start = initial_state ? "given" : StartStateName(options.start);
  summary.ik = controller.kind == ControllerKind::kSchedule ? "schedule" : IkMethodName(options.ik);
  summary.actuator = controlled ? ActuatorKindName(actuator) : "";
  summary.rho_inf = options.integrator == IntegratorKind::kGeneralizedAlpha ? options.rho_inf : 0.0;
  summary.control_rate_hz = options.control_rate;
  summary.elements_per_cable = n;
  summary.duration_s = num_periods * control_period;
  summary.time_step_s = h;
  summary.winch_lag_s = lag;
  summary.tension_min_n = Eigen::VectorXd::Constant(num_cables, INFINITY);
  summary.tension_max_n = Eigen::VectorXd::Constant(num_cables, -INFINITY);
  summary.slack_events_per_cable.assign(num_cables, 0);

  const int stride = options.output_interval > 0
                         ? std::max(1, static_cast<int>(std::lround(options.output_interval * options.control_rate)))
                         : 1;
  const long num_samples = options.record_series ? num_periods / stride + 1 : 0;
  SimulationSeries& series = result.series;
  if (options.record_series) {
    series.time.reserve(num_samples);
    for (Eigen::Matrix3Xd* m : {&series.ee_position, &series.ee_desired, &series.ee_velocity,
                                &series.ee_velocity_desired, &series.cable1_midpoint})
      m->resize(3, num_samples);
    for (Eigen::MatrixXd* m : {&series.tension_ee_end, &series.tension_min, &series.length_nominal,
                               &series.delta_length, &series.winch_rate, &series.command})
      m->resize(num_cables, num_samples);
  }

  // Scratch (the loop below does not allocate).
  Eigen::VectorXd force(ndof), tension_ee(num_cables), offset(num_cables), rate(num_cables),
      command = Eigen::VectorXd::Zero(num_cables), previous_offset(num_cables), nominal_now(num_cables);
  Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic> slack(num_cables, n);
  AxisStats ee_error, ee_velocity_error, midpoint;

  auto state_x = [&]() -> const Eigen::VectorXd& { return ga ? ga->x() : rk4->x(); };
  auto state_v = [&]() -> const Eigen::VectorXd& { return ga ? ga->v() : rk4->v(); };
  // Element tensions at the current state (the GA's last evaluation is at the accepted state).
  auto refresh_tensions = [&](double t) {
    if (rk4 || !ga) dynamics.Evaluate(t, state_x(), state_v(), &force, nullptr, nullptr);
  };
  const double diverged_tension = kDivergedTensionFactor * model.robot().tension_max;
  // Returns false when a tension shows a numerical blow-up.
  auto track_tensions = [&](bool first) {
    const Eigen::MatrixXd& te = dynamics.element_tensions();
    if (!(te.maxCoeff() <= diverged_tension)) return false;
    for (int i = 0; i < num_cables; ++i) {
      summary.tension_min_n[i] = std::min(summary.tension_min_n[i], te.row(i).minCoeff());
      summary.tension_max_n[i] = std::max(summary.tension_max_n[i], te.row(i).maxCoeff());
      for (int k = 0; k < n; ++k) {
        const bool now = te(i, k) <= 0.0;
        if (now && !first && !slack(i, k)) {
          ++summary.slack_events;
          ++summary.slack_events_per_cable[i];
        }
        slack(i, k) = now;
      }
    }
    return true;
  };
  auto offsets_at = [&](double t, Eigen::VectorXd* out, Eigen::VectorXd* rates) {
    for (int i = 0; i < num_cables; ++i) {
      (*out)[i] = controlled ? winch.Offset(t, i) : 0.0;
      (*rates)[i] = controlled ? winch.Rate(t, i) : 0.0;
    }
  };
  long sample = 0;
  auto record = [&](double t) {
    const Eigen::VectorXd& x = state_x();
    const Eigen::VectorXd& v = state_v();
    const TrajectoryPoint desired = trajectory.Evaluate(t);
    const Eigen::Vector3d e = x.tail<3>() - desired.position, ev = v.tail<3>() - desired.velocity;
    const Eigen::Vector3d mid = Cable1Midpoint(model, x);
    ee_error.Add(e);
    ee_velocity_error.Add(ev);
    midpoint.Add(mid);
    for (int i = 0; i < num_cables; ++i) {
      summary.winch_command_peak = std::max(summary.winch_command_peak, std::abs(command[i]));
      summary.winch_offset_peak_m = std::max(summary.winch_offset_peak_m, std::abs(offset[i]));
      summary.winch_rate_peak_m_s = std::max(summary.winch_rate_peak_m_s, std::abs(rate[i]));
    }
    if (!options.record_series || (t > 0 && (std::lround(t * options.control_rate) % stride) != 0)) return;
    if (sample >= num_samples) return;
    series.time.push_back(t);
    series.ee_position.col(sample) = x.tail<3>();
    series.ee_desired.col(sample) = desired.position;
    series.ee_velocity.col(sample) = v.tail<3>();
    series.ee_velocity_desired.col(sample) = desired.velocity;
    series.cable1_midpoint.col(sample) = mid;
    series.tension_ee_end.col(sample) = tension_ee;
    series.tension_min.col(sample) = dynamics.element_tensions().rowwise().minCoeff();
    nominal->Lengths(t, &nominal_now);
    series.length_nominal.col(sample) = nominal_now;
    series.delta_length.col(sample) = offset;
    series.winch_rate.col(sample) = rate;
    series.command.col(sample) = command;
    ++sample;
  };
  // The controller at a control instant: measures, commands, holds.
  auto control = [&](double t) {
    tension_ee = dynamics.element_tensions().col(n - 1);
    if (!controlled) return;
    offsets_at(t, &offset, &rate);
    vibration_controller->Step(t, tension_ee, offset, command);
    winch.Hold(t, command);
    if (winch.jumps()) {
      // The offsets step to the command now: the integrator's stored force must see them.
      if (ga) ga->RefreshForce();
    }
  };

  refresh_tensions(0.0);  // (the GA's Initialize evaluated the state already)
  track_tensions(true);
  offsets_at(0.0, &offset, &rate);
  previous_offset = offset;
  control(0.0);
  if (controlled && winch.jumps()) {
    offsets_at(0.0, &offset, &rate);
    rate = (offset - previous_offset) * options.control_rate;
  }
  record(0.0);
  summary.setup_time_s = std::chrono::duration<double>(Clock::now() - setup_start).count();

  // One implicit step of size dt; a Newton failure is retried as two halves (recursively).
  IntegratorStats last_stats;
  auto advance = [&](auto& self, double dt, int depth) -> bool {
    last_stats = ga->Step(dt);
    summary.newton_iterations += last_stats.iterations;
    summary.factorizations += last_stats.factorizations;
    summary.max_newton_iterations = std::max(summary.max_newton_iterations, last_stats.iterations);
    if (last_stats.converged) return true;
    if (depth >= options.max_step_halvings || !std::isfinite(last_stats.correction)) return false;
    ++summary.step_subdivisions;
    return self(self, 0.5 * dt, depth + 1) && self(self, 0.5 * dt, depth + 1);
  };

  const auto loop_start = Clock::now();
  for (long period = 0; period < num_periods && result.status == SimulationStatus::kCompleted; ++period) {
    const double t0 = period * control_period;
    for (int sub = 0; sub < substeps; ++sub) {
      const double t_end = t0 + (sub + 1) * h;
      if (ga) {
        if (!advance(advance, h, 0)) {
          result.status = std::isfinite(last_stats.correction) ? SimulationStatus::kNewtonFailure
                                                               : SimulationStatus::kNonFinite;
          result.message = "Newton did not converge at t = " + Num(ga->time()) + " s even with h/" +
                           std::to_string(1 << options.max_step_halvings) + " (" +
                           std::to_string(last_stats.iterations) + " iterations, last correction " +
                           Num(last_stats.correction) + " m)";
          break;
        }
      } else {
        rk4->Step(h);
        if (!rk4->x().allFinite() || !rk4->v().allFinite()) {
          result.status = SimulationStatus::kNonFinite;
          result.message = "the explicit integrator diverged at t = " + Num(t_end) + " s";
          break;
        }
        refresh_tensions(t_end);
      }
      ++summary.steps;
      if (!track_tensions(false)) {
        result.status = SimulationStatus::kDiverged;
        result.message = "diverged at t = " + Num(t_end) + " s: an element tension exceeds " +
                         Num(diverged_tension) + " N (try a smaller step or rho_inf)";
        break;
      }
    }
    if (result.status != SimulationStatus::kCompleted) break;
    const double t1 = (period + 1) * control_period;
    result.time_reached = t1;
    offsets_at(t1, &previous_offset, &rate);
    control(t1);
    offsets_at(t1, &offset, &rate);
    if (controlled && winch.jumps()) rate = (offset - previous_offset) * options.control_rate;
    record(t1);
  }
  summary.wall_time_s = std::chrono::duration<double>(Clock::now() - loop_start).count();
  if (options.record_series) {
    for (Eigen::Matrix3Xd* m : {&series.ee_position, &series.ee_desired, &series.ee_velocity,
                                &series.ee_velocity_desired, &series.cable1_midpoint})
      m->conservativeResize(3, sample);
    for (Eigen::MatrixXd* m : {&series.tension_ee_end, &series.tension_min, &series.length_nominal,
                               &series.delta_length, &series.winch_rate, &series.command})
      m->conservativeResize(num_cables, sample);
  }

  constexpr double kMm = 1e3;
  summary.ee_error_max_mm = kMm * ee_error.max_abs;
  summary.ee_error_mean_mm = kMm * ee_error.mean_abs();
  summary.ee_error_rms_mm = kMm * ee_error.rms();
  summary.ee_velocity_error_max_mm_s = kMm * ee_velocity_error.max_abs;
  summary.ee_velocity_error_mean_mm_s = kMm * ee_velocity_error.mean_abs();
  summary.ee_velocity_error_rms_mm_s = kMm * ee_velocity_error.rms();
  summary.cable1_midpoint_max_mm = kMm * midpoint.max_abs;
  summary.cable1_midpoint_range_mm = kMm * (midpoint.max - midpoint.min);
  summary.min_tension_n = summary.tension_min_n.minCoeff();
  for (int i = 0; i < num_cables; ++i) {
    if (summary.tension_min_n[i] <= 0.0) summary.slack_cables.push_back(i);
  }
  summary.status = SimulationStatusName(result.status);
  summary.message = result.message;
  summary.real_time_factor = summary.wall_time_s > 0 ? result.time_reached / summary.wall_time_s : 0.0;
  return result;
}

// ---------------------------------------------------------------------------------------------

std::string SimulationSummaryToJson(const SimulationSummary& s) {
  auto vec = [](const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); };
  auto vec3 = [](const Eigen::Vector3d& v) { return std::vector<double>{v[0], v[1], v[2]}; };
  constexpr double kMm = 1e3;
  nlohmann::ordered_json j;
  j["ee_error_max_mm"] = vec3(s.ee_error_max_mm);
  j["ee_error_mean_mm"] = vec3(s.ee_error_mean_mm);
  j["ee_error_rms_mm"] = vec3(s.ee_error_rms_mm);
  j["ee_velocity_error_max_mm_s"] = vec3(s.ee_velocity_error_max_mm_s);
  j["ee_velocity_error_mean_mm_s"] = vec3(s.ee_velocity_error_mean_mm_s);
  j["ee_velocity_error_rms_mm_s"] = vec3(s.ee_velocity_error_rms_mm_s);
  j["cable1_midpoint_max_mm"] = vec3(s.cable1_midpoint_max_mm);
  j["cable1_midpoint_range_mm"] = vec3(s.cable1_midpoint_range_mm);
  j["min_tension_n"] = s.min_tension_n;
  j["cable_tension_min_n"] = vec(s.tension_min_n);
  j["cable_tension_max_n"] = vec(s.tension_max_n);
  j["slack_events"] = s.slack_events;
  j["slack_events_per_cable"] = s.slack_events_per_cable;
  j["slack_cables"] = s.slack_cables;
  j["winch_command_peak"] = s.winch_command_peak;
  j["winch_command_unit"] = s.actuator == "length" ? "m" : "m/s";
  j["winch_offset_peak_mm"] = kMm * s.winch_offset_peak_m;
  j["winch_rate_peak_mm_s"] = kMm * s.winch_rate_peak_m_s;
  j["controller"] = s.controller;
  j["actuator"] = s.actuator;
  j["integrator"] = s.integrator;
  j["rho_inf"] = s.rho_inf;
  j["start"] = s.start;
  j["ik"] = s.ik;
  j["elements_per_cable"] = s.elements_per_cable;
  j["control_rate_hz"] = s.control_rate_hz;
  j["duration_s"] = s.duration_s;
  j["time_step_s"] = s.time_step_s;
  j["winch_lag_s"] = s.winch_lag_s;
  j["steps"] = s.steps;
  j["newton_iterations"] = s.newton_iterations;
  j["max_newton_iterations"] = s.max_newton_iterations;
  j["factorizations"] = s.factorizations;
  j["step_subdivisions"] = s.step_subdivisions;
  j["status"] = s.status;
  j["message"] = s.message;
  j["setup_time_s"] = s.setup_time_s;
  j["wall_time_s"] = s.wall_time_s;
  j["real_time_factor"] = s.real_time_factor;
  return j.dump(2) + "\n";
}

std::string SimulationSeriesToCsv(const SimulationSeries& s) {
  const int num_cables = static_cast<int>(s.tension_ee_end.rows());
  std::ostringstream out;
  out.precision(10);
  out << "t_s,ee_x_m,ee_y_m,ee_z_m,ee_desired_x_m,ee_desired_y_m,ee_desired_z_m,"
         "ee_error_x_mm,ee_error_y_mm,ee_error_z_mm,ee_vx_m_s,ee_vy_m_s,ee_vz_m_s,"
         "ee_velocity_error_x_mm_s,ee_velocity_error_y_mm_s,ee_velocity_error_z_mm_s,"
         "cable1_mid_axial_mm,cable1_mid_lateral_mm,cable1_mid_normal_mm";
  const char* per_cable[] = {"tension_ee_n", "tension_min_n", "length_nominal_m", "delta_length_mm",
                             "winch_rate_mm_s", "command"};
  for (const char* name : per_cable)
    for (int i = 0; i < num_cables; ++i) out << ',' << name << '_' << (i + 1);
  out << '\n';
  for (std::size_t k = 0; k < s.time.size(); ++k) {
    const Eigen::Vector3d e = 1e3 * (s.ee_position.col(k) - s.ee_desired.col(k));
    const Eigen::Vector3d ev = 1e3 * (s.ee_velocity.col(k) - s.ee_velocity_desired.col(k));
    out << s.time[k];
    for (const Eigen::Vector3d& v : {Eigen::Vector3d(s.ee_position.col(k)), Eigen::Vector3d(s.ee_desired.col(k)), e,
                                     Eigen::Vector3d(s.ee_velocity.col(k)), ev,
                                     Eigen::Vector3d(1e3 * s.cable1_midpoint.col(k))})
      out << ',' << v[0] << ',' << v[1] << ',' << v[2];
    for (int i = 0; i < num_cables; ++i) out << ',' << s.tension_ee_end(i, k);
    for (int i = 0; i < num_cables; ++i) out << ',' << s.tension_min(i, k);
    for (int i = 0; i < num_cables; ++i) out << ',' << s.length_nominal(i, k);
    for (int i = 0; i < num_cables; ++i) out << ',' << 1e3 * s.delta_length(i, k);
    for (int i = 0; i < num_cables; ++i) out << ',' << 1e3 * s.winch_rate(i, k);
    for (int i = 0; i < num_cables; ++i) out << ',' << s.command(i, k);
    out << '\n';
  }
  return out.str();
}

}  // namespace cdpm

namespace cdpm {

void WriteSimulationFiles(const SimulationResult& result, const std::string& directory) {
  std::error_code error;
  std::filesystem::create_directories(directory, error);
  if (error) throw InputError(directory + ": cannot create the directory: " + error.message());
  detail::WriteFileAtomically(directory + "/timeseries.csv", SimulationSeriesToCsv(result.series));
  detail::WriteFileAtomically(directory + "/summary.json", SimulationSummaryToJson(result.summary));
}

}  // namespace cdpm
