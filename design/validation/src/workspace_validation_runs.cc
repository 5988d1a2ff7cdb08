// (c) of the workspace validation (workspace_validation_parts.h): nonlinear simulations of
// trajectories the design never saw, with the schedule and with zero gains, as the jobs of a
// JobDistribution; each job keeps the figures the checks need (WorkspaceRunFigures).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <utility>

#include "cdpm/design/fe_model.h"
#include "cdpm/design/inverse_kinematics.h"
#include "cdpm/design/number_format.h"
#include "cdpm/design/simulation.h"
#include "validation_check.h"
#include "workspace_validation_parts.h"

namespace cdpm {
namespace {

// The moving-average window that separates vibration from the quasi-static tracking error [s]:
// longer than the EE modes' periods (docs/model.md §7).
constexpr double kVibrationWindow = 1.0;

// The residual vibration of a run, per axis [mm]: the RMS over t >= from of the EE error
// e = x_EE − p(t) minus its centred moving average over `window` seconds (the quasi-static
// tracking error, which on a coarse grid is the interpolation error of L₀ and no vibration).
Eigen::Vector3d VibrationRmsMm(const SimulationSeries& series, double from, double window) {
  const std::size_t count = series.time.size();
  if (count < 2) return Eigen::Vector3d::Constant(std::nan(""));
  Eigen::Matrix3Xd e = series.ee_position - series.ee_desired;
  // Prefix sums for the moving average.
  Eigen::Matrix3Xd prefix = Eigen::Matrix3Xd::Zero(3, static_cast<Eigen::Index>(count) + 1);
  for (std::size_t k = 0; k < count; ++k) prefix.col(k + 1) = prefix.col(k) + e.col(k);
  const double dt = (series.time.back() - series.time.front()) / static_cast<double>(count - 1);
  const long half = std::max(1L, std::lround(0.5 * window / dt));
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int used = 0;
  for (std::size_t k = 0; k < count; ++k) {
    if (series.time[k] < from) continue;
    const long lo = std::max(0L, static_cast<long>(k) - half), hi = std::min(static_cast<long>(count) - 1, static_cast<long>(k) + half);
    const Eigen::Vector3d mean = (prefix.col(hi + 1) - prefix.col(lo)) / static_cast<double>(hi - lo + 1);
    sum += (e.col(k) - mean).cwiseAbs2();
    ++used;
  }
  if (used == 0) return Eigen::Vector3d::Constant(std::nan(""));
  return 1e3 * (sum / used).cwiseSqrt();
}

// Every sampled p(t), 1 ms apart, inside the box.
bool InsideBox(const WorkspaceSchedule& schedule, const Trajectory& trajectory) {
  const Eigen::Vector3d lo = schedule.box_min(), hi = schedule.box_max();
  const double slack = 1e-9 * std::max(1.0, (hi - lo).maxCoeff());
  const long samples = std::max(1L, static_cast<long>(std::ceil(trajectory.duration() / 1e-3)));
  for (long j = 0; j <= samples; ++j) {
    const Eigen::Vector3d p = trajectory.Evaluate(trajectory.duration() * j / samples).position;
    if ((p.array() < lo.array() - slack).any() || (p.array() > hi.array() + slack).any()) return false;
  }
  return true;
}

WorkspaceRunFigures RunFigures(const SimulationResult& run, double from) {
  WorkspaceRunFigures f;
  f.status = run.status;
  f.message = run.message;
  f.time_reached = run.time_reached;
  f.duration_s = run.summary.duration_s;
  f.slack_events = run.summary.slack_events;
  f.min_tension_n = run.summary.min_tension_n;
  f.ee_error_max_mm = run.summary.ee_error_max_mm;
  f.residual_vibration_rms_mm = VibrationRmsMm(run.series, from, kVibrationWindow);
  return f;
}

ByteBuffer RunFiguresBytes(const WorkspaceRunFigures& f) {
  ByteWriter out;
  out.Put(static_cast<std::int32_t>(f.status));
  out.PutString(f.message);
  out.Put(f.time_reached);
  out.Put(f.duration_s);
  out.Put<std::int32_t>(f.slack_events);
  out.Put(f.min_tension_n);
  out.PutDoubles(f.ee_error_max_mm.data(), 3);
  out.PutDoubles(f.residual_vibration_rms_mm.data(), 3);
  return std::move(out.buffer());
}

WorkspaceRunFigures RunFiguresFromBytes(const ByteBuffer& bytes) {
  ByteReader in(bytes);
  WorkspaceRunFigures f;
  f.status = static_cast<SimulationStatus>(in.Get<std::int32_t>());
  f.message = in.GetString();
  f.time_reached = in.Get<double>();
  f.duration_s = in.Get<double>();
  f.slack_events = in.Get<std::int32_t>();
  f.min_tension_n = in.Get<double>();
  in.GetDoubles(f.ee_error_max_mm.data(), 3);
  in.GetDoubles(f.residual_vibration_rms_mm.data(), 3);
  if (!in.at_end()) throw std::logic_error("byte stream: a run's figures longer than their contents");
  return f;
}

}  // namespace

namespace detail {

void CheckWorkspaceSimulations(const WorkspaceSchedule& schedule, const WorkspaceValidationOptions& options,
                               JobDistribution* distribution, WorkspaceValidationReport* report) {
  const WorkspaceScheduleData& data = schedule.data();
  std::vector<WorkspaceSimulationRun>& runs = report->runs;
  const Trajectory circle = WorkspaceCircle(options.circle_ramp_time);
  if (InsideBox(schedule, circle)) {
    runs.push_back({"paper-circle", circle, {}, {}});
    if (options.circle_ramp_time > 0) {
      report->notes.push_back("simulation paper-circle: angular rate ramped up over " +
                              FormatShortest(options.circle_ramp_time) + " s (C2 start from rest), then one period");
    }
  } else {
    report->notes.push_back("simulation: the paper circle leaves the region; not simulated");
  }
  runs.push_back({"diagonal-line", WorkspaceDiagonalLine(schedule, options.speed), {}, {}});
  runs.push_back({"random-spline", WorkspaceRandomSpline(schedule, options.spline_waypoints, options.speed, options.seed), {}, {}});
  IkMethod ik = IkMethod::kSag;
  if (data.design) IkMethodFromName(data.design->ik, &ik);
  const FeModel model(data.robot);
  // "Without control": the same machine, nominal lengths L_nom(p(t), p̈(t)) of the schedule, with
  // every gain zero (ΔL ≡ 0 from rest). The interpolation error of L₀ (docs/model.md §10) is then
  // common to both runs, and the difference is the controller's.
  WorkspaceScheduleData zero_data = data;
  for (WorkspaceNode& node : zero_data.nodes) {
    if (!node.feasible) continue;
    node.K_T.setZero();
    if (node.K_L.size()) node.K_L.setZero();
    if (node.K_A.size()) node.K_A.setZero();
  }
  const WorkspaceSchedule zero_gains = WorkspaceSchedule::FromData(std::move(zero_data));
  const int count = static_cast<int>(runs.size());
  // Job 2r: run r with the schedule, 2r + 1: with zero gains.
  std::vector<ByteBuffer> results;
  distribution->RunJobs(
      2 * count,
      [&](int job) {
        const WorkspaceSimulationRun& run = runs[static_cast<std::size_t>(job / 2)];
        SimulationOptions so;
        so.ik = ik;
        so.record_series = true;
        so.twin_threads = 1;
        SimulationController controller;
        controller.kind = ControllerKind::kSchedule;
        controller.workspace = job % 2 == 0 ? &schedule : &zero_gains;
        const double from = options.residual_from_fraction * run.trajectory.duration();
        return RunFiguresBytes(RunFigures(Simulate(model, run.trajectory, controller, so), from));
      },
      nullptr, &results);
  for (int job = 0; job < 2 * count; ++job) {
    WorkspaceSimulationRun& run = runs[static_cast<std::size_t>(job / 2)];
    (job % 2 == 0 ? run.scheduled : run.uncontrolled) = RunFiguresFromBytes(results[static_cast<std::size_t>(job)]);
  }
  const char* axes[] = {"x", "y", "z"};
  auto& checks = report->checks;
  for (const WorkspaceSimulationRun& run : runs) {
    const std::string prefix = "simulation." + run.name + ".";
    const WorkspaceRunFigures& a = run.scheduled;
    const WorkspaceRunFigures& b = run.uncontrolled;
    const double duration = run.trajectory.duration();
    checks.push_back(detail::MakeCheck(prefix + "completed", a.time_reached, CheckRelation::kGreaterEqual,
                                       a.duration_s - 1e-9, "s",
                                       a.status == SimulationStatus::kCompleted ? "with the schedule" : a.message));
    checks.push_back(detail::MakeCheck(prefix + "slack_events", a.slack_events, CheckRelation::kEqual, 0, "",
                                       "min tension " + FormatSignificant(a.min_tension_n, 4) + " N"));
    const double from = options.residual_from_fraction * duration;
    const Eigen::Vector3d& with = a.residual_vibration_rms_mm;
    const Eigen::Vector3d& without = b.residual_vibration_rms_mm;
    for (int i = 0; i < 3; ++i) {
      checks.push_back(detail::MakeCheck(prefix + "residual_vibration_rms_" + axes[i], with[i], CheckRelation::kLess,
                                         without[i], "mm",
                                         "RMS of the EE error minus its 1 s moving average from t = " +
                                             FormatSignificant(from, 4) + " s; limit: the same run with zero gains"));
    }
    std::string note = "simulation " + run.name + " (" + FormatSignificant(duration, 4) + " s): max |e| x, y, z";
    for (int i = 0; i < 3; ++i) {
      note += std::string(i ? "," : "") + " " + FormatSignificant(a.ee_error_max_mm[i], 4) + " (zero gains " +
              FormatSignificant(b.ee_error_max_mm[i], 4) + ")";
    }
    report->notes.push_back(note + " mm");
  }
}

}  // namespace detail

Trajectory WorkspaceCircle(double ramp_time) {
  if (ramp_time <= 0) return PaperCircle();
  const Trajectory seed = PaperCircle();
  return Trajectory::RampedCircle(Eigen::Vector3d::Zero(), 1.0, seed.duration(), 0.0, ramp_time, "paper-circle");
}

Trajectory WorkspaceDiagonalLine(const WorkspaceSchedule& schedule, double speed) {
  const Eigen::Vector3d lo = schedule.box_min(), hi = schedule.box_max(), span = hi - lo;
  const Eigen::Vector3d start = lo + 0.1 * span, end = hi - 0.1 * span;
  const double duration = std::max(4.0, std::ceil(10.0 * (end - start).norm() / speed) / 10.0);  // whole 0.1 s
  return Trajectory::Line(start, end, duration, "diagonal-line");
}

Trajectory WorkspaceRandomSpline(const WorkspaceSchedule& schedule, int waypoints, double speed, std::uint32_t seed) {
  const Eigen::Vector3d lo = schedule.box_min(), hi = schedule.box_max(), span = hi - lo;
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  std::mt19937 rng(seed + 1);  // not the random points' stream
  std::vector<Eigen::Vector3d> raw(static_cast<std::size_t>(waypoints));
  for (Eigen::Vector3d& p : raw) {
    for (int d = 0; d < 3; ++d) p[d] = lo[d] + span[d] * (0.2 + 0.6 * detail::UniformDraw(rng));
  }
  double scale = 1.0;
  for (int attempt = 0;; ++attempt, scale *= 0.8) {
    std::vector<Eigen::Vector3d> points;
    std::vector<double> times{0.0};
    for (const Eigen::Vector3d& p : raw) points.push_back(centre + scale * (p - centre));
    for (std::size_t k = 1; k < points.size(); ++k) {
      times.push_back(times.back() + std::max(1.0, std::ceil(10.0 * (points[k] - points[k - 1]).norm() / speed) / 10.0));
    }
    Trajectory spline = Trajectory::Waypoints(times, points, SplineEnd::kClamped, "random-spline");
    if (InsideBox(schedule, spline) || attempt == 8) return spline;
  }
}

}  // namespace cdpm
