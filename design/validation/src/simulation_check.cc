#include "simulation_check.h"

#include <cmath>
#include <optional>
#include <string>

#include "cdpm/design/fe_model.h"
#include "cdpm/design/number_format.h"
#include "cdpm/design/parallel_for.h"
#include "cdpm/design/platform_model.h"
#include "cdpm/design/scheduled_gains.h"
#include "cdpm/design/start_from_rest.h"
#include "validation_check.h"

namespace cdpm::detail {
namespace {

// RMS over t >= from [s] of the EE position error per axis [mm] (NaN when no point is there).
Eigen::Vector3d ResidualRmsMm(const SimulationSeries& series, double from) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int count = 0;
  for (std::size_t k = 0; k < series.time.size(); ++k) {
    if (series.time[k] < from) continue;
    const Eigen::Index j = static_cast<Eigen::Index>(k);
    sum += (series.ee_position.col(j) - series.ee_desired.col(j)).cwiseAbs2();
    ++count;
  }
  if (count == 0) return Eigen::Vector3d::Constant(std::nan(""));
  return 1e3 * (sum / count).cwiseSqrt();
}

// "min tension 0 N; slack: cable 2 (10 events); without control: 719 events": which cables, and
// whether the run without control slacks too (then the trajectory, not the gains, is the cause).
std::string SlackDetail(const SimulationSummary& with, const SimulationSummary& without) {
  std::string detail = "min tension " + FormatSignificant(with.min_tension_n, 4) + " N";
  if (with.slack_events == 0) return detail;
  detail += "; slack:";
  for (std::size_t i = 0; i < with.slack_events_per_cable.size(); ++i) {
    if (with.slack_events_per_cable[i] == 0) continue;
    detail += " cable " + std::to_string(i) + " (" + std::to_string(with.slack_events_per_cable[i]) + " events)";
  }
  return detail + "; without control: " + std::to_string(without.slack_events) + " events";
}

}  // namespace

double DefaultSimulationDuration(const ScheduleData& data, const Trajectory& trajectory, double* rest_tail_s) {
  constexpr double kRest = 1e-9;  // [m/s, m/s², rad/s, rad/s²]
  const double range = data.s_max - data.s_min;
  *rest_tail_s = 0.0;
  if (data.periodic || trajectory.periodic()) return range;
  const TrajectoryPoint end = trajectory.Evaluate(data.s_max);
  bool at_rest = end.velocity.norm() <= kRest && end.acceleration.norm() <= kRest;
  if (trajectory.has_orientation()) {
    const OrientationPoint o = trajectory.EvaluateOrientation(data.s_max);
    at_rest = at_rest && o.angular_velocity.norm() <= kRest && o.angular_acceleration.norm() <= kRest;
  }
  if (at_rest) *rest_tail_s = range;
  return range + *rest_tail_s;
}

void CheckSimulation(const GainSchedule& schedule, const ValidationOptions& options, int threads,
                     ValidationReport* report) {
  const ScheduleData& data = schedule.data();
  const ScheduleContext& context = report->context;
  // A point mass's FE dynamics or a rigid platform's Newton–Euler dynamics (simulation.h).
  std::optional<FeModel> point_mass;
  std::optional<PlatformModel> platform;
  if (data.robot.platform) {
    platform.emplace(data.robot);
  } else {
    point_mass.emplace(data.robot);
  }
  SimulationOptions so;
  double rest_tail = 0.0;
  so.duration = options.simulation_duration > 0 ? options.simulation_duration
                                                : DefaultSimulationDuration(data, context.trajectory, &rest_tail);
  if (rest_tail > 0) {
    report->context.notes.push_back("simulation: " + FormatSignificant(so.duration, 4) + " s, the trajectory's " +
                                    FormatSignificant(so.duration - rest_tail, 4) + " s then " +
                                    FormatSignificant(rest_tail, 4) +
                                    " s at rest (the default for a trajectory ending at rest; --duration sets it)");
  }
  so.ik = context.ik;
  auto simulate = [&](const SimulationController& controller) {
    return platform ? Simulate(*platform, context.trajectory, controller, so)
                    : Simulate(*point_mass, context.trajectory, controller, so);
  };
  ParallelFor(2, threads, [&](int run) {
    if (run == 0) {
      report->scheduled = simulate(SimulationController{ControllerKind::kSchedule, &schedule});
    } else {
      report->uncontrolled = simulate(SimulationController{ControllerKind::kNone, nullptr});
    }
  });
  const SimulationResult& a = report->scheduled;
  const SimulationResult& b = report->uncontrolled;
  auto& checks = report->checks;
  checks.push_back(MakeCheck("simulation.completed", a.time_reached, CheckRelation::kGreaterEqual, so.duration - 1e-9, "s",
                             a.status == SimulationStatus::kCompleted ? "with the schedule" : a.message));
  checks.push_back(MakeCheck("simulation.slack_events", a.summary.slack_events, CheckRelation::kEqual, 0, "",
                             SlackDetail(a.summary, b.summary)));
  if (a.summary.slack_events > 0 && point_mass) {
    // Whether the start from rest is the cause (start_from_rest.h), on the linear model at s = 0.
    const std::optional<StartFromRest> start = PredictStartFromRest(
        *point_mass, context.trajectory, context.ik, StructuralDamping{data.provenance.structural_alpha,
                                                                       data.provenance.structural_beta},
        ActuatorModel{data.actuator, data.winch_lag}, GainsOf(data.samples.front()));
    const std::string warning = start ? StartFromRestWarning(*start, data.robot.tension_min) : "";
    if (!warning.empty()) report->context.notes.push_back("slack: " + warning);
  }
  const char* axes[] = {"x", "y", "z"};
  const double from = options.residual_from_fraction * so.duration;
  const Eigen::Vector3d residual_scheduled = ResidualRmsMm(a.series, from);
  const Eigen::Vector3d residual_uncontrolled = ResidualRmsMm(b.series, from);
  for (int i = 0; i < 3; ++i) {
    checks.push_back(MakeCheck(std::string("simulation.residual_vibration_rms_") + axes[i],
                               residual_scheduled[i], CheckRelation::kLess, residual_uncontrolled[i], "mm",
                               "RMS of the EE error from t = " + FormatSignificant(from, 4) +
                                   " s; limit: the same run without control"));
  }
  // Per axis: what, then the largest and a second measure, with the schedule and without control.
  auto note = [&](const std::string& what, const char* second, const char* unit, const Eigen::Vector3d& a_max,
                  const Eigen::Vector3d& b_max, const Eigen::Vector3d& a_second, const Eigen::Vector3d& b_second) {
    for (int i = 0; i < 3; ++i) {
      report->context.notes.push_back(
          "simulation from rest, " + what + axes[i] + ": max |e| " + FormatSignificant(a_max[i], 4) + " " + unit +
          " (no control " + FormatSignificant(b_max[i], 4) + "), " + second + " " + FormatSignificant(a_second[i], 4) +
          " " + unit + " (no control " + FormatSignificant(b_second[i], 4) + ")");
    }
  };
  note("axis ", "mean |e|", "mm", a.summary.ee_error_max_mm, b.summary.ee_error_max_mm, a.summary.ee_error_mean_mm,
       b.summary.ee_error_mean_mm);
  if (platform) {
    note("orientation about ", "RMS", "mrad", a.summary.ee_orientation_error_max_mrad,
         b.summary.ee_orientation_error_max_mrad, a.summary.ee_orientation_error_rms_mrad,
         b.summary.ee_orientation_error_rms_mrad);
  }
}

}  // namespace cdpm::detail
