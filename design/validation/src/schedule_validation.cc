#include "cdpm/design/schedule_validation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "cdpm/design/actuator_model.h"
#include "cdpm/design/closed_loop.h"
#include "cdpm/design/fe_model.h"
#include "cdpm/design/linearization.h"
#include "cdpm/design/nominal_point.h"
#include "cdpm/design/static_equilibrium.h"
#include "cdpm/runtime/demand.h"
#include "cdpm/runtime/input_error.h"
#include "cdpm/runtime/schedule_interpolator.h"
#include "json/json_field.h"

namespace cdpm {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Recorded figures must be reproduced at the samples to this (ζ is dimensionless; the spectral
// abscissa relative to max(1, |a|)): the same IK and the same analysis, so only the solvers'
// tolerances separate them.
constexpr double kReproductionTolerance = 1e-4;
// The runtime's interpolated nominal lengths must stay this close to the recomputed IK between
// samples [m]: a length error moves the EE by about as much.
constexpr double kLengthInterpolationLimit = 1e-3;

// RMS over t >= from of the EE position error per axis [mm] (NaN when no point is there).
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

ValidationCheck MakeCheck(std::string name, double value, const std::string& relation, double limit,
                          std::string unit, std::string detail = "") {
  ValidationCheck c{std::move(name), false, value, limit, relation, std::move(unit), std::move(detail)};
  if (std::isnan(value) || std::isnan(limit)) {
    c.passed = false;
  } else if (relation == "<") {
    c.passed = value < limit;
  } else if (relation == "<=") {
    c.passed = value <= limit;
  } else if (relation == ">=") {
    c.passed = value >= limit;
  } else if (relation == ">") {
    c.passed = value > limit;
  } else {
    CDPM_DEMAND(relation == "==");
    c.passed = value == limit;
  }
  return c;
}

std::string Format(double value) {
  char text[48];
  std::snprintf(text, sizeof(text), "%.4g", value);
  return text;
}

std::string AtS(double s) { return "at s = " + Format(s) + " s"; }

const std::string* Extra(const ScheduleProvenance& p, std::initializer_list<const char*> keys,
                         std::string* found_key) {
  for (const char* key : keys) {
    if (auto it = p.extras.find(key); it != p.extras.end()) {
      *found_key = key;
      return &it->second;
    }
  }
  return nullptr;
}

double ExtraNumber(const ScheduleProvenance& p, const std::string& key, const std::string& text) {
  try {
    std::size_t used = 0;
    const double v = std::stod(text, &used);
    if (used == text.size() && std::isfinite(v)) return v;
  } catch (const std::exception&) {
  }
  throw InputError("schedule.provenance." + key + ": expected a number, got \"" + text + "\"");
}

// One evaluation point of the closed-loop scan.
struct PointResult {
  ClosedLoopFigures figures;
  double length_error = 0.0;  // max |L_interp − L_nominal| [m]
  std::string error;          // the IK or equilibrium failed here
};

// A model variant for (b) and (c).
struct Variant {
  std::string name;  // the checks' prefix
  RobotDescription robot;
  ActuatorModel actuator;
  bool recompute_ik = true;  // true: IK at p(s) (b); false: equilibrium under the schedule's L(s)
};

// Evaluates the closed loop at every s of `points` for one variant, split over threads in
// contiguous chunks (each warm-starts its solves from its previous point).
std::vector<PointResult> ScanVariant(const GainSchedule& schedule, const ScheduleContext& context,
                                     const Variant& variant, const std::vector<double>& points,
                                     int threads) {
  const FeModel model(variant.robot);
  std::vector<PointResult> results(points.size());
  auto work = [&](std::size_t begin, std::size_t end) {
    ScheduleWorkspace workspace(schedule);
    ScheduleEvaluation evaluation(schedule);
    Equilibrium previous;
    bool have_previous = false;
    for (std::size_t k = begin; k < end; ++k) {
      PointResult& r = results[k];
      const TrajectoryPoint tp = context.trajectory.Evaluate(points[k]);
      Evaluate(schedule, points[k], &workspace, &evaluation);
      try {
        Equilibrium eq;
        if (variant.recompute_ik) {
          eq = SolveInverseKinematics(model, tp.position, tp.acceleration, context.ik,
                                      have_previous ? &previous : nullptr);
        } else {
          EquilibriumOptions eo;
          eo.ee_force = -variant.robot.ee_mass * tp.acceleration;
          eq = SolveEquilibrium(model, evaluation.lengths, eo, have_previous ? &previous.x : nullptr);
        }
        previous = eq;
        have_previous = true;
        LinearModel linear = Linearize(model, eq);
        ApplyStructuralDamping(StructuralDamping{context.structural_alpha, context.structural_beta}, &linear);
        r.length_error = (evaluation.lengths - eq.L).cwiseAbs().maxCoeff();
        r.figures = AnalyzeClosedLoop(linear, variant.actuator, Gains{evaluation.K_T, evaluation.K_L},
                                      context.targets.participation_min);
      } catch (const std::exception& e) {
        r.error = e.what();
        have_previous = false;
      }
    }
  };
  threads = std::max(1, std::min<int>(threads, static_cast<int>(points.size())));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) {
    pool.emplace_back(work, points.size() * t / threads, points.size() * (t + 1) / threads);
  }
  work(0, points.size() / threads);
  for (auto& th : pool) th.join();
  return results;
}

// The worst figures over a scan, with where they occur.
struct Worst {
  double abscissa = -kInf, damping = kInf, decay = kInf, length_error = 0.0;
  double s_abscissa = 0, s_damping = 0, s_decay = 0, s_length = 0;
  std::string first_error;
  int failures = 0;
};

Worst WorstOf(const std::vector<PointResult>& results, const std::vector<double>& points) {
  Worst w;
  for (std::size_t k = 0; k < results.size(); ++k) {
    const PointResult& r = results[k];
    if (!r.error.empty()) {
      if (w.failures++ == 0) w.first_error = AtS(points[k]) + ": " + r.error;
      continue;
    }
    const ClosedLoopFigures& f = r.figures;
    if (f.spectral_abscissa > w.abscissa) w.abscissa = f.spectral_abscissa, w.s_abscissa = points[k];
    if (f.min_ee_damping < w.damping) w.damping = f.min_ee_damping, w.s_damping = points[k];
    if (f.min_ee_decay < w.decay) w.decay = f.min_ee_decay, w.s_decay = points[k];
    if (r.length_error > w.length_error) w.length_error = r.length_error, w.s_length = points[k];
  }
  if (w.failures > 0) {  // a point without figures fails every figure check
    w.abscissa = kInf;
    w.damping = w.decay = -kInf;
  }
  return w;
}

std::string Where(const Worst& w, double s) {
  return w.failures > 0 ? std::to_string(w.failures) + " point(s) failed, first " + w.first_error
                        : AtS(s);
}

}  // namespace

void ValidationOptions::Validate() const {
  auto fail = [](const std::string& field, double value, const std::string& rule) {
    throw InputError("validation." + field + " = " + Format(value) + ": " + rule);
  };
  if (points_between_samples < 1) fail("points_between_samples", points_between_samples, "must be >= 1");
  if (!(ee_mass_variation >= 0 && ee_mass_variation < 1)) fail("ee_mass_variation", ee_mass_variation, "must be in [0, 1)");
  for (double lag : winch_lags) {
    if (!(lag > 0 && std::isfinite(lag))) fail("winch_lags", lag, "must be > 0");
  }
  if (element_factor < 1) fail("element_factor", element_factor, "must be >= 1");
  if (!(robust_damping_fraction >= 0 && robust_damping_fraction <= 1)) {
    fail("robust_damping_fraction", robust_damping_fraction, "must be in [0, 1]");
  }
  if (!(lag_damping_floor >= 0 && lag_damping_floor <= 1)) {
    fail("lag_damping_floor", lag_damping_floor, "must be in [0, 1]");
  }
  if (!(residual_from_fraction >= 0 && residual_from_fraction < 1)) {
    fail("residual_from_fraction", residual_from_fraction, "must be in [0, 1)");
  }
  if (!(simulation_duration >= 0 && std::isfinite(simulation_duration))) {
    fail("simulation_duration", simulation_duration, "must be >= 0");
  }
  if (threads < 0) fail("threads", threads, "must be >= 0");
}

bool ValidationReport::passed() const {
  return !checks.empty() &&
         std::all_of(checks.begin(), checks.end(), [](const ValidationCheck& c) { return c.passed; });
}

std::string ReadScheduleFile(const std::string& path) { return detail::ReadTextFile(path); }

ValidationCheck CheckScheduleFingerprint(const std::string& schedule_json,
                                         const RobotDescription* reference_robot) {
  const nlohmann::json root = detail::ParseJsonText(schedule_json, "schedule");
  const detail::JsonField file(root, "schedule");
  const std::string recorded = file.RequireObject()["robot_fingerprint"].String();
  const RobotDescription embedded = ParseRobotJson(file["robot"].json().dump(), "schedule.robot");
  const std::string embedded_fingerprint = RobotFingerprint(embedded);

  std::string reference_name;
  RobotDescription reference = embedded;
  if (reference_robot != nullptr) {
    reference = *reference_robot;
    reference_name = "the given robot";
  } else if (embedded.name == PaperRobot().name) {
    reference = PaperRobot();
    reference_name = "the embedded paper robot (the schedule's robot is named \"" + embedded.name + "\")";
  } else {
    reference_name = "the schedule's own robot (no --robot given: only the file's integrity is checked)";
  }
  const std::string reference_fingerprint = RobotFingerprint(reference);
  std::string detail;
  if (recorded != embedded_fingerprint) {
    detail = "recorded " + recorded + " is not the embedded robot's " + embedded_fingerprint;
  } else if (recorded != reference_fingerprint) {
    detail = "recorded " + recorded + " is not " + reference_fingerprint + " of " + reference_name;
  } else {
    detail = recorded + " = " + reference_name;
  }
  const bool ok = recorded == embedded_fingerprint && recorded == reference_fingerprint;
  return MakeCheck("fingerprint", ok ? 1.0 : 0.0, "==", 1.0, "", detail);
}

ScheduleContext ReadScheduleContext(const GainSchedule& schedule) {
  const ScheduleData& data = schedule.data();
  const ScheduleProvenance& p = data.provenance;
  ScheduleContext c;
  std::string key;

  // Trajectory: the recorded one, else the paper circle for the paper robot's 10 s periodic
  // schedule, else a C2 spline through the samples' EE positions.
  const std::string* trajectory_text = Extra(p, {"trajectory_json", "trajectory"}, &key);
  if (trajectory_text != nullptr && trajectory_text->find('{') == std::string::npos) {
    trajectory_text = nullptr;  // a name only
  }
  if (trajectory_text != nullptr) {
    c.trajectory = ParseTrajectoryJson(*trajectory_text, "schedule.provenance." + key);
    c.notes.push_back("trajectory: " + c.trajectory.name() + " (provenance." + key + ")");
  } else if (RobotFingerprint(data.robot) == RobotFingerprint(PaperRobot()) && data.periodic &&
             std::abs(data.s_max - data.s_min - PaperCircle().duration()) < 1e-9) {
    c.trajectory = PaperCircle();
    c.notes.push_back("trajectory: not recorded; the paper circle (paper robot, 10 s periodic)");
  } else {
    std::vector<double> times;
    std::vector<Eigen::Vector3d> positions;
    for (const auto& sample : data.samples) {
      times.push_back(sample.s - data.samples.front().s);
      positions.push_back(sample.ee_position);
    }
    if (data.periodic) {
      times.push_back(data.s_max - data.s_min);
      positions.push_back(data.samples.front().ee_position);
    }
    c.trajectory = Trajectory::Waypoints(times, positions,
                                         data.periodic ? SplineEnd::kPeriodic : SplineEnd::kClamped,
                                         "samples-spline", "schedule.samples");
    c.notes.push_back("trajectory: not recorded; a C2 spline through the samples' EE positions");
  }

  // IK method: recorded, else the one that reproduces the first sample's lengths.
  if (const std::string* text = Extra(p, {"ik", "ik_method"}, &key)) {
    if (*text == "sag") {
      c.ik = IkMethod::kSag;
    } else if (*text == "massless") {
      c.ik = IkMethod::kMassless;
    } else {
      throw InputError("schedule.provenance." + key + ": expected \"sag\" or \"massless\", got \"" + *text + "\"");
    }
    c.notes.push_back(std::string("IK: ") + IkMethodName(c.ik) + " (provenance." + key + ")");
  } else {
    const FeModel model(data.robot);
    const ScheduleSample& first = data.samples.front();
    const TrajectoryPoint tp = c.trajectory.Evaluate(first.s);
    double best = kInf;
    for (IkMethod method : {IkMethod::kSag, IkMethod::kMassless}) {
      try {
        const double err = (SolveInverseKinematics(model, tp.position, tp.acceleration, method).L -
                            first.lengths).cwiseAbs().maxCoeff();
        if (err < best) best = err, c.ik = method;
      } catch (const InputError&) {
      }
    }
    c.notes.push_back(std::string("IK: not recorded; ") + IkMethodName(c.ik) +
                      " reproduces the first sample's lengths best");
  }

  // Structural damping the design assumed (model.md §6); the robot's own when none is recorded.
  c.structural_alpha = p.structural_alpha;
  c.structural_beta = p.structural_beta;
  if (c.structural_alpha == 0 && c.structural_beta == 0) {
    c.structural_alpha = data.robot.rayleigh_alpha;
    c.structural_beta = data.robot.rayleigh_beta;
  }
  c.notes.push_back("structural damping: alpha = " + Format(c.structural_alpha) + " 1/s, beta = " +
                    Format(c.structural_beta) + " s");

  // Targets: recorded, else the recorded per-sample figures.
  ScheduleTargets& t = c.targets;
  if (const std::string* text = Extra(p, {"participation_min"}, &key)) {
    t.participation_min = ExtraNumber(p, key, *text);
  }
  if (const std::string* text = Extra(p, {"damping_target", "zeta_target", "min_ee_damping_target"}, &key)) {
    t.min_ee_damping = ExtraNumber(p, key, *text);
    t.damping_source = "provenance." + key;
  } else {
    t.min_ee_damping = kInf;
    for (const auto& sample : data.samples) t.min_ee_damping = std::min(t.min_ee_damping, sample.min_ee_damping);
    t.damping_source = "min of the samples' recorded min_ee_damping (no target recorded)";
  }
  if (const std::string* text = Extra(p, {"decay_min", "sigma_min", "min_ee_decay_target"}, &key)) {
    t.min_ee_decay = ExtraNumber(p, key, *text);
    t.decay_source = "provenance." + key;
  } else {
    t.min_ee_decay = 0.0;
    t.decay_source = "no decay target recorded: sigma > 0 only";
  }
  return c;
}

ValidationReport ValidateSchedule(const GainSchedule& schedule, const ValidationOptions& options) {
  options.Validate();
  const auto start = std::chrono::steady_clock::now();
  const ScheduleData& data = schedule.data();
  ValidationReport report;
  report.context = ReadScheduleContext(schedule);
  const ScheduleContext& context = report.context;
  const int threads = options.threads > 0
                          ? options.threads
                          : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));

  // Evaluation points: every sample and points_between_samples between neighbours (and, for a
  // periodic schedule, between the last sample and the period's end).
  std::vector<double> points;
  std::vector<bool> at_sample;
  const int K = schedule.num_samples();
  for (int k = 0; k < K; ++k) {
    const double s0 = data.samples[k].s;
    const double s1 = k + 1 < K ? data.samples[k + 1].s : (data.periodic ? data.s_max + data.samples[0].s - data.s_min : s0);
    points.push_back(s0);
    at_sample.push_back(true);
    if (s1 == s0) continue;
    for (int j = 1; j <= options.points_between_samples; ++j) {
      points.push_back(s0 + (s1 - s0) * j / (options.points_between_samples + 1));
      at_sample.push_back(false);
    }
  }

  // (b) the nominal closed loop along s.
  const ActuatorModel actuator{data.actuator, data.winch_lag};
  Variant nominal{"nominal", data.robot, actuator, true};
  auto phase = std::chrono::steady_clock::now();
  auto lap = [&phase] {
    const auto now = std::chrono::steady_clock::now();
    const double seconds = std::chrono::duration<double>(now - phase).count();
    phase = now;
    return seconds;
  };
  const std::vector<PointResult> scan = ScanVariant(schedule, context, nominal, points, threads);
  const Worst w = WorstOf(scan, points);
  for (std::size_t k = 0; k < points.size(); ++k) {
    const PointResult& r = scan[k];
    const bool ok = r.error.empty();
    report.scan.s.push_back(points[k]);
    report.scan.at_sample.push_back(at_sample[k]);
    report.scan.min_ee_damping.push_back(ok ? r.figures.min_ee_damping : NAN);
    report.scan.min_ee_decay.push_back(ok ? r.figures.min_ee_decay : NAN);
    report.scan.spectral_abscissa.push_back(ok ? r.figures.spectral_abscissa : NAN);
    report.scan.length_error.push_back(ok ? r.length_error : NAN);
  }
  // Reproduction of the recorded nominal lengths and figures at the samples.
  double sample_length_error = 0, damping_diff = 0, abscissa_diff = 0, s_len = 0, s_damp = 0, s_abs = 0;
  int sample_index = 0;
  for (std::size_t k = 0; k < points.size(); ++k) {
    if (!at_sample[k]) continue;
    const ScheduleSample& sample = data.samples[sample_index++];
    const PointResult& r = scan[k];
    if (!r.error.empty()) {
      sample_length_error = damping_diff = abscissa_diff = kInf;
      continue;
    }
    if (r.length_error > sample_length_error) sample_length_error = r.length_error, s_len = sample.s;
    const double dz = std::abs(r.figures.min_ee_damping - sample.min_ee_damping);
    if (dz > damping_diff) damping_diff = dz, s_damp = sample.s;
    const double da = std::abs(r.figures.spectral_abscissa - sample.spectral_abscissa) /
                      std::max(1.0, std::abs(sample.spectral_abscissa));
    if (da > abscissa_diff) abscissa_diff = da, s_abs = sample.s;
  }
  const std::string between = std::to_string(points.size()) + " points (" + std::to_string(K) +
                              " samples + " + std::to_string(options.points_between_samples) +
                              " between neighbours)";
  auto& checks = report.checks;
  checks.push_back(MakeCheck("nominal.lengths_at_samples", sample_length_error, "<=", 1e-6, "m",
                             std::string("recomputed ") + IkMethodName(context.ik) + " IK vs recorded, worst " + AtS(s_len)));
  checks.push_back(MakeCheck("nominal.lengths_interpolated", w.length_error, "<=", kLengthInterpolationLimit, "m",
                             "runtime's L(s) vs recomputed IK over " + between + ", worst " + Where(w, w.s_length)));
  checks.push_back(MakeCheck("closed_loop.spectral_abscissa", w.abscissa, "<", 0.0, "1/s",
                             "strict stability over " + between + ", worst " + Where(w, w.s_abscissa)));
  checks.push_back(MakeCheck("closed_loop.min_ee_damping", w.damping, ">=", context.targets.min_ee_damping, "",
                             "limit: " + context.targets.damping_source + "; worst " + Where(w, w.s_damping)));
  checks.push_back(MakeCheck("closed_loop.min_ee_decay", w.decay,
                             context.targets.min_ee_decay > 0 ? ">=" : ">", context.targets.min_ee_decay, "1/s",
                             "limit: " + context.targets.decay_source + "; worst " + Where(w, w.s_decay)));
  checks.push_back(MakeCheck("closed_loop.recorded_damping_reproduced", damping_diff, "<=", kReproductionTolerance, "",
                             "max |zeta recomputed - recorded| at the samples, worst " + AtS(s_damp)));
  checks.push_back(MakeCheck("closed_loop.recorded_abscissa_reproduced", abscissa_diff, "<=", kReproductionTolerance, "",
                             "max |a recomputed - recorded| / max(1, |a|) at the samples, worst " + AtS(s_abs)));

  report.scan_time_s = lap();

  // (c) robustness: model errors the design did not see. The machine runs the schedule's L(s),
  // so each variant is linearised at its equilibrium under L(s), not at a recomputed IK.
  std::vector<double> robust_points;
  for (std::size_t k = 0; k < points.size(); ++k) {
    // The samples and the midpoints between them (the middle one of the in-between points).
    const int j = static_cast<int>(k) % (options.points_between_samples + 1);
    if (at_sample[k] || j == (options.points_between_samples + 1) / 2) robust_points.push_back(points[k]);
  }
  std::vector<Variant> variants;
  for (double sign : {-1.0, 1.0}) {
    if (!options.robustness || options.ee_mass_variation == 0) break;
    Variant v{"", data.robot, actuator, false};
    v.robot.ee_mass *= 1 + sign * options.ee_mass_variation;
    v.name = "robust.ee_mass_" + std::string(sign < 0 ? "-" : "+") + Format(100 * options.ee_mass_variation) + "%";
    variants.push_back(v);
  }
  if (options.robustness && data.actuator == ActuatorKind::kRate) {
    for (double lag : options.winch_lags) {
      Variant v{"robust.winch_lag_" + Format(1000 * lag) + "ms", data.robot, ActuatorModel{data.actuator, lag}, false};
      variants.push_back(v);
    }
  }
  if (options.robustness && options.element_factor > 1) {
    Variant v{"robust.elements_x" + std::to_string(options.element_factor), data.robot, actuator, false};
    v.robot.elements_per_cable *= options.element_factor;
    variants.push_back(v);
  }
  const double robust_damping = options.robust_damping_fraction * context.targets.min_ee_damping;
  // The refined-mesh variant costs ~(2n)³/n³ = 8 times more per point: it is checked at the
  // samples only (the interpolation between samples is covered by the nominal scan).
  std::vector<double> sample_points;
  for (const auto& sample : data.samples) sample_points.push_back(sample.s);
  for (const Variant& v : variants) {
    const bool refined = v.robot.elements_per_cable != data.robot.elements_per_cable;
    const std::vector<double>& where = refined ? sample_points : robust_points;
    const std::string robust_where =
        std::to_string(where.size()) + (refined ? " points (the samples)" : " points (samples + midpoints)");
    const auto results = ScanVariant(schedule, context, v, where, threads);
    const Worst rw = WorstOf(results, where);
    const std::string model_note = "n = " + std::to_string(v.robot.elements_per_cable) + ", m = " +
                                   Format(v.robot.ee_mass) + " kg, tau = " +
                                   Format(1000 * v.actuator.winch_lag) + " ms; ";
    checks.push_back(MakeCheck(v.name + ".spectral_abscissa", rw.abscissa, "<", 0.0, "1/s",
                               model_note + robust_where + ", worst " + Where(rw, rw.s_abscissa)));
    const bool lag = v.actuator.winch_lag > 0;
    checks.push_back(MakeCheck(v.name + ".min_ee_damping", rw.damping, ">=",
                               lag ? options.lag_damping_floor : robust_damping, "",
                               (lag ? std::string("floor for a lag inside the loop bandwidth")
                                    : Format(options.robust_damping_fraction) + " x the nominal limit") +
                                   ", worst " + Where(rw, rw.s_damping)));
  }

  report.robustness_time_s = lap();

  // (d) the nonlinear machine along the trajectory, with and without the schedule.
  if (options.simulate) {
    const FeModel model(data.robot);
    SimulationOptions so;
    so.duration = options.simulation_duration > 0 ? options.simulation_duration : data.s_max - data.s_min;
    so.ik = context.ik;
    std::thread uncontrolled_run([&] {
      report.uncontrolled = Simulate(model, context.trajectory, SimulationController{ControllerKind::kNone, nullptr}, so);
    });
    report.scheduled = Simulate(model, context.trajectory, SimulationController{ControllerKind::kSchedule, &schedule}, so);
    uncontrolled_run.join();
    const SimulationResult& a = report.scheduled;
    const SimulationResult& b = report.uncontrolled;
    checks.push_back(MakeCheck("simulation.completed", a.time_reached, ">=", so.duration - 1e-9, "s",
                               a.status == SimulationStatus::kCompleted ? "with the schedule" : a.message));
    checks.push_back(MakeCheck("simulation.slack_events", a.summary.slack_events, "==", 0, "",
                               "min tension " + Format(a.summary.min_tension_n) + " N"));
    const char* axes[] = {"x", "y", "z"};
    const double from = options.residual_from_fraction * so.duration;
    const Eigen::Vector3d residual_scheduled = ResidualRmsMm(a.series, from);
    const Eigen::Vector3d residual_uncontrolled = ResidualRmsMm(b.series, from);
    for (int i = 0; i < 3; ++i) {
      checks.push_back(MakeCheck(std::string("simulation.residual_vibration_rms_") + axes[i],
                                 residual_scheduled[i], "<", residual_uncontrolled[i], "mm",
                                 "RMS of the EE error from t = " + Format(from) +
                                     " s; limit: the same run without control"));
    }
    for (int i = 0; i < 3; ++i) {
      report.context.notes.push_back(
          std::string("simulation from rest, axis ") + axes[i] + ": max |e| " +
          Format(a.summary.ee_error_max_mm[i]) + " mm (no control " + Format(b.summary.ee_error_max_mm[i]) +
          "), mean |e| " + Format(a.summary.ee_error_mean_mm[i]) + " mm (no control " +
          Format(b.summary.ee_error_mean_mm[i]) + ")");
    }
  }
  report.simulation_time_s = lap();
  report.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

std::string ValidationTable(const std::vector<ValidationCheck>& checks) {
  std::ostringstream out;
  char line[512];
  std::snprintf(line, sizeof(line), "%-44s %12s %-3s %-12s %-5s %s\n", "check", "value", "", "limit", "", "detail");
  out << line;
  for (const auto& c : checks) {
    const std::string unit = c.unit.empty() ? "" : " " + c.unit;
    std::snprintf(line, sizeof(line), "%-44s %12s %-3s %-12s %-5s %s\n", c.name.c_str(),
                  Format(c.value).c_str(), c.relation.c_str(), (Format(c.limit) + unit).c_str(),
                  c.passed ? "PASS" : "FAIL", c.detail.c_str());
    out << line;
  }
  const auto failed = std::count_if(checks.begin(), checks.end(), [](const ValidationCheck& c) { return !c.passed; });
  out << (failed == 0 ? "all " + std::to_string(checks.size()) + " checks passed\n"
                      : std::to_string(failed) + " of " + std::to_string(checks.size()) + " checks FAILED\n");
  return out.str();
}

std::string ValidationJson(const std::vector<ValidationCheck>& checks,
                           const std::vector<std::string>& notes, double wall_time_s) {
  nlohmann::json rows = nlohmann::json::array();
  bool passed = !checks.empty();
  auto number = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(Format(v)); };
  for (const auto& c : checks) {
    passed = passed && c.passed;
    rows.push_back({{"name", c.name}, {"passed", c.passed}, {"value", number(c.value)},
                    {"limit", number(c.limit)}, {"relation", c.relation}, {"unit", c.unit},
                    {"detail", c.detail}});
  }
  nlohmann::json root = {{"passed", passed}, {"checks", rows}, {"notes", notes},
                         {"wall_time_s", wall_time_s}};
  return root.dump(2) + "\n";
}

}  // namespace cdpm
