#include "cdpm/design/scenario_study.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <sstream>

#include <nlohmann/json.hpp>
#include <unsupported/Eigen/MatrixFunctions>

#include "cdpm/design/lqr_reference.h"
#include "cdpm/design/number_format.h"
#include "cdpm/design/parallel_for.h"
#include "cdpm/runtime/demand.h"
#include "cdpm/runtime/input_error.h"
#include "linear_response.h"

namespace cdpm {
namespace detail {
namespace {

const char* kAxisNames[] = {"x", "y", "z"};

// One simulation of the study: a scenario's run with one controller.
struct ScenarioJob {
  int scenario = 0, controller = 0;
  Trajectory trajectory = PaperCircle();
  const GainSchedule* schedule = nullptr;
  SimulationOptions options;
};

enum class Where { kSmoothStart, kHold, kCircle };

struct ScenarioSpec {
  std::string key, title;
  Where where = Where::kHold;
  std::vector<Disturbance> disturbances;
  double duration = 0.0;
  int axis = -1;
  bool psd = false;
};

const GainSchedule* ScheduleFor(const ScenarioController& c, Where where) {
  switch (where) {
    case Where::kSmoothStart: return c.smooth_start;
    case Where::kHold: return c.hold;
    case Where::kCircle: return c.circle;
  }
  return nullptr;
}

Disturbance Impulse(double J, int axis, double t0) {
  Disturbance d;
  d.kind = DisturbanceKind::kImpulse;
  d.impulse = J;
  d.axis = axis;
  d.start = t0;
  d.spec = "impulse:" + FormatSignificant(J, 6) + "," + kAxisNames[axis] + "," + FormatSignificant(t0, 6);
  return d;
}

}  // namespace
}  // namespace detail

void ScenarioStudyOptions::Validate() const {
  auto fail = [](const std::string& field, double value, const std::string& rule) {
    std::ostringstream out;
    out << "scenarios." << field << " = " << value << ": " << rule;
    throw InputError(out.str());
  };
  auto positive = [&](const char* field, double v) {
    if (!(v > 0.0) || !std::isfinite(v)) fail(field, v, "must be > 0 and finite");
  };
  positive("impulse", std::abs(impulse));
  if (!(impulse_time >= 0.0) || !std::isfinite(impulse_time)) fail("impulse_time", impulse_time, "must be >= 0");
  positive("window", window);
  positive("payload_fraction", payload_fraction);
  positive("gust_rms", gust_rms);
  positive("gust_corner_hz", gust_corner_hz);
  positive("gust_duration", gust_duration);
  if (!(smooth_start_duration >= 0.0) || !std::isfinite(smooth_start_duration)) {
    fail("smooth_start_duration", smooth_start_duration, "must be >= 0 (0: the trajectory's)");
  }
  if (!(residual_from >= 0.0)) fail("residual_from", residual_from, "must be >= 0");
  positive("output_interval", output_interval);
  positive("psd_segment", psd_segment);
  positive("psd_max_frequency_hz", psd_max_frequency_hz);
  if (threads < 1) fail("threads", threads, "must be >= 1");
}

double SettlingTime(const std::vector<double>& time, const std::vector<double>& error) {
  CDPM_DEMAND(time.size() == error.size());
  if (time.empty()) return 0.0;
  double peak = 0.0;
  for (double v : error) peak = std::max(peak, std::abs(v));
  if (!(peak > 0.0)) return 0.0;
  for (std::size_t k = error.size(); k-- > 0;) {
    if (std::abs(error[k]) > 0.05 * peak) return time[k] - time.front();
  }
  return 0.0;
}

Eigen::Vector3d ScenarioReduction(const Eigen::Vector3d& uncontrolled, const Eigen::Vector3d& controlled) {
  Eigen::Vector3d r;
  for (int a = 0; a < 3; ++a) r[a] = 100.0 * (1.0 - controlled[a] / uncontrolled[a]);
  return r;
}

void ComputeReductions(std::vector<ScenarioRow>* rows) {
  for (ScenarioRow& row : *rows) {
    if (row.reference < 0 || !row.ran) continue;
    CDPM_DEMAND(row.reference < static_cast<int>(rows->size()));
    const ScenarioRow& ref = (*rows)[row.reference];
    if (!ref.ran) continue;
    row.rms_reduction_percent = ScenarioReduction(ref.rms_mm, row.rms_mm);
    row.peak_reduction_percent = ScenarioReduction(ref.peak_mm, row.peak_mm);
    // An axis the disturbance did not excite without control (rounding, as the simulation's
    // settling rule) has no meaningful reduction.
    for (int a = 0; a < 3; ++a) {
      if (!(ref.rms_mm[a] > 1e-6 * ref.rms_mm.maxCoeff())) row.rms_reduction_percent[a] = NAN;
      if (!(ref.peak_mm[a] > 1e-6 * ref.peak_mm.maxCoeff())) row.peak_reduction_percent[a] = NAN;
    }
  }
}

ScenarioRow MotionRow(const std::string& key, const std::string& label, const SimulationResult& run,
                      double residual_from) {
  ScenarioRow row;
  row.controller = key;
  row.label = label;
  row.ran = run.summary.steps > 0;
  row.status = SimulationStatusName(run.status);
  if (!row.ran) return row;
  const SimulationSeries& s = run.series;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), peak = Eigen::Vector3d::Zero();
  int count = 0;
  for (std::size_t k = 0; k < s.time.size(); ++k) {
    const Eigen::Vector3d e = 1000.0 * (s.ee_position.col(k) - s.ee_desired.col(k));
    peak = peak.cwiseMax(e.cwiseAbs());
    if (s.time[k] >= residual_from - 1e-9) sum += e.cwiseAbs2(), ++count;
  }
  row.peak_mm = peak;
  if (count > 0) row.rms_mm = (sum / count).cwiseSqrt();
  row.slack_events = run.summary.slack_events;
  row.min_tension_n = run.summary.min_tension_n;
  row.winch_rate_peak_m_s = run.summary.winch_rate_peak_m_s;
  if (run.status != SimulationStatus::kCompleted) row.note = run.message;
  return row;
}

GainBlockSummary SummariseGains(const std::string& label, const GainSchedule& schedule) {
  const ScheduleData& d = schedule.data();
  GainBlockSummary g;
  g.label = label;
  g.sensors = SensorSet{true, d.sensors.anchor_tension, d.sensors.ee_velocity}.ListName();
  g.samples = static_cast<int>(d.samples.size());
  auto widen = [](Eigen::Vector2d* range, double value) {
    (*range)[0] = std::isnan((*range)[0]) ? value : std::min((*range)[0], value);
    (*range)[1] = std::isnan((*range)[1]) ? value : std::max((*range)[1], value);
  };
  for (const ScheduleSample& s : d.samples) {
    widen(&g.k_t, s.K_T.norm());
    if (s.K_L.size() > 0) widen(&g.k_l, s.K_L.norm());
    if (d.sensors.anchor_tension) widen(&g.k_a, s.K_A.norm());
    if (d.sensors.ee_velocity) widen(&g.k_v, s.K_V.norm());
  }
  if (!d.samples.empty() && d.sensors.anchor_tension) g.first_k_a = d.samples.front().K_A;
  if (!d.samples.empty() && d.sensors.ee_velocity) g.first_k_v = d.samples.front().K_V;
  return g;
}

ScenarioStudy RunScenarioStudy(const ScenarioStudyInputs& in, const ScenarioStudyOptions& o) {
  using namespace detail;
  const auto start = std::chrono::steady_clock::now();
  o.Validate();
  if (in.model == nullptr) throw InputError("scenarios: no model");
  if (in.controllers.empty() || in.controllers.front().kind != ControllerKind::kNone) {
    throw InputError("scenarios: the first controller must be no control (the reference of the reductions)");
  }
  const FeModel& model = *in.model;
  const double mass = model.robot().ee_mass;

  // The scenarios, in the order of the tables (docs/report-command.md "Scenarios").
  std::vector<ScenarioSpec> specs;
  if (in.smooth_start) {
    const double d = o.smooth_start_duration > 0 ? o.smooth_start_duration : in.smooth_start->duration();
    specs.push_back({"smooth_start", "smooth start along the circle (" + in.smooth_start->name() + ", " +
                                         FormatSignificant(in.smooth_start->duration(), 4) + " s)",
                     Where::kSmoothStart, {}, d, -1, false});
  }
  const double t0 = o.impulse_time, end = o.impulse_time + o.window;
  const std::string J = FormatSignificant(o.impulse, 4);
  for (int a = 0; a < 3; ++a) {
    specs.push_back({std::string("hammer_hold_") + kAxisNames[a],
                     "hammer J = " + J + " N*s along " + kAxisNames[a] + " at t = " + FormatSignificant(t0, 3) +
                         " s, EE held at the centre",
                     Where::kHold, {Impulse(o.impulse, a, t0)}, end, a, true});
  }
  for (int a = 0; a < 3; ++a) {
    specs.push_back({std::string("hammer_circle_") + kAxisNames[a],
                     "hammer J = " + J + " N*s along " + kAxisNames[a] + " at t = " + FormatSignificant(t0, 3) +
                         " s, on the moving circle",
                     Where::kCircle, {Impulse(o.impulse, a, t0)}, end, a, false});
  }
  {
    Disturbance d;
    d.kind = DisturbanceKind::kPayload;
    d.mass_change = o.payload_fraction * mass;
    d.start = t0;
    d.spec = "payload:" + FormatSignificant(d.mass_change, 6) + "," + FormatSignificant(t0, 6);
    specs.push_back({"payload_hold", "payload step +" + FormatSignificant(100 * o.payload_fraction, 3) + " % (" +
                                         FormatSignificant(d.mass_change, 4) + " kg) at t = " +
                                         FormatSignificant(t0, 3) + " s, EE held at the centre",
                     Where::kHold, {d}, end, 2, false});
  }
  {
    Disturbance d;
    d.kind = DisturbanceKind::kGust;
    d.rms = o.gust_rms;
    d.corner_hz = o.gust_corner_hz;
    d.seed = o.gust_seed;
    d.spec = "gust:" + FormatSignificant(o.gust_rms, 6) + "," + FormatSignificant(o.gust_corner_hz, 6) + "," +
             std::to_string(o.gust_seed);
    specs.push_back({"gust_hold", "gust " + FormatSignificant(o.gust_rms, 3) + " N RMS per axis, corner " +
                                      FormatSignificant(o.gust_corner_hz, 3) + " Hz, " +
                                      FormatSignificant(o.gust_duration, 3) + " s, EE held at the centre",
                     Where::kHold, {d}, o.gust_duration, -1, true});
  }

  const Trajectory hold = Trajectory::Hold(in.hold_point, kTrajectoryLimits.max_duration, "hold-centre");
  std::vector<ScenarioJob> jobs;
  ScenarioStudy study;
  for (const auto& c : in.controllers) study.controllers.push_back(c.label);
  for (const auto& c : in.controllers) {
    if (c.circle != nullptr) study.gains.push_back(SummariseGains(c.label, *c.circle));
  }
  study.scenarios.resize(specs.size());
  for (std::size_t i = 0; i < specs.size(); ++i) {
    const ScenarioSpec& spec = specs[i];
    ScenarioResult& result = study.scenarios[i];
    result.key = spec.key;
    result.title = spec.title;
    result.motion = spec.disturbances.empty();
    result.excited_axis = spec.axis;
    for (std::size_t c = 0; c < in.controllers.size(); ++c) {
      const ScenarioController& controller = in.controllers[c];
      ScenarioRow row;
      row.controller = controller.key;
      row.label = controller.label;
      row.reference = 0;
      const GainSchedule* schedule = ScheduleFor(controller, spec.where);
      if (controller.kind != ControllerKind::kNone && schedule == nullptr) {
        row.note = controller.missing_note.empty() ? "no schedule for this trajectory" : controller.missing_note;
        result.rows.push_back(row);
        continue;
      }
      result.rows.push_back(row);
      ScenarioJob job;
      job.scenario = static_cast<int>(i);
      job.controller = static_cast<int>(c);
      job.trajectory = spec.where == Where::kSmoothStart ? *in.smooth_start
                       : spec.where == Where::kCircle   ? in.circle
                                                        : hold;
      job.schedule = schedule;
      job.options.duration = spec.duration;
      job.options.ik = controller.ik;
      job.options.output_interval = o.output_interval;
      job.options.disturbances = spec.disturbances;
      job.options.twin_threads = 1;  // the study's own lanes run the jobs in parallel
      jobs.push_back(std::move(job));
    }
  }

  // The simulations, then two more tasks: the linear hammer reference and the limit chart.
  const int num_jobs = static_cast<int>(jobs.size());
  std::vector<SimulationResult> runs(num_jobs);
  std::vector<std::string> task_notes(num_jobs + 2);
  ParallelFor(num_jobs + 3, o.threads, [&](int t) {
    if (t < num_jobs) {
      const ScenarioJob& job = jobs[t];
      SimulationController controller{in.controllers[job.controller].kind, job.schedule};
      runs[t] = Simulate(model, job.trajectory, controller, job.options);
      return;
    }
    if (t == num_jobs + 2) {  // each sensor set against the LQR bound (sensor_set_comparison.h)
      if (in.actuator.kind != ActuatorKind::kRate) {
        study.sensor_sets.where = "not compared: the comparison's designs need the rate actuator";
        return;
      }
      SensorSetComparisonOptions options;
      options.impulse = o.impulse;
      options.hammer_window = o.window;
      options.residual_from = o.residual_from;
      options.gust_rms = o.gust_rms;
      options.gust_corner_hz = o.gust_corner_hz;
      options.gust_duration = o.gust_duration;
      study.sensor_sets =
          ComparePaperSensorSets(model, in.circle, in.hold_point, in.ik, in.damping, in.actuator, options);
      return;
    }
    if (t == num_jobs) {  // the full-state LQR reference for the held hammer
      LinearHammerReference& ref = study.lqr;
      ref.structural_beta = in.damping.beta;
      const NominalPoint point = ComputeNominalPoint(model, in.hold_point, Eigen::Vector3d::Zero(), in.ik,
                                                     in.damping, "scenarios: the hold point");
      const VibrationLqrReference vib = ComputeVibrationLqr(point.linear, in.actuator);
      Eigen::MatrixXd A, B;
      OpenLoopPlant(point.linear, in.actuator, &A, &B);
      const double h = 1e-3;  // the control period of the nonlinear runs
      const int steps = static_cast<int>(std::lround(o.window / h));
      for (int a = 0; a < 3; ++a) {
        const Eigen::VectorXd s0 = o.impulse * vib.impulse_states.col(a);
        LinearResponse(A, s0, point.linear.ee_dof, h, steps, ref.none_rms_mm.col(a), ref.none_peak_mm.col(a),
                       ref.none_settling_s.col(a));
      }
      ref.solved = vib.lqr.solved();
      ref.message = vib.lqr.message;
      if (!ref.solved) return;
      ref.impulse_cost = Eigen::Vector3d(vib.impulse_cost[0], vib.impulse_cost[1], vib.impulse_cost[2]);
      ref.h2_cost = vib.h2_cost;
      const Eigen::MatrixXd closed = A - B * vib.lqr.K;
      for (int a = 0; a < 3; ++a) {
        const Eigen::VectorXd s0 = o.impulse * vib.impulse_states.col(a);
        LinearResponse(closed, s0, point.linear.ee_dof, h, steps, ref.rms_mm.col(a), ref.peak_mm.col(a),
                       ref.settling_s.col(a));
      }
      return;
    }
    // The per-mode limits at the circle's start (docs/limits-command.md).
    const TrajectoryPoint p = in.circle.Evaluate(0.0);
    const NominalPoint point = ComputeNominalPoint(model, p.position, p.acceleration, in.ik, in.damping,
                                                   "scenarios: the circle's start");
    ModeLimitsOptions options;
    options.participation_min = in.participation_min;
    const ModeLimitsReport report = AnalyzeModeLimits(model, point.equilibrium, point.linear, in.actuator,
                                                      in.start_gains ? &*in.start_gains : nullptr, options);
    study.limits.modes = report.modes;
    study.limits.notes = report.notes;
    std::ostringstream where;
    where << "the circle's start, EE at (" << FormatSignificant(p.position.x(), 4) << ", "
          << FormatSignificant(p.position.y(), 4) << ", " << FormatSignificant(p.position.z(), 4)
          << ") m, beta = " << FormatSignificant(in.damping.beta, 3) << " s";
    study.limits.where = where.str();
  });

  // Figures, traces and spectra.
  for (int t = 0; t < num_jobs; ++t) {
    const ScenarioJob& job = jobs[t];
    const SimulationResult& run = runs[t];
    ScenarioResult& result = study.scenarios[job.scenario];
    const ScenarioSpec& spec = specs[job.scenario];
    ScenarioRow& row = result.rows[job.controller];
    const ScenarioController& controller = in.controllers[job.controller];
    if (result.motion) {
      const int reference = row.reference;
      row = MotionRow(controller.key, controller.label, run, o.residual_from);
      row.reference = reference;
    } else {
      const SimulationSummary& s = run.summary;
      row.ran = s.steps > 0;
      row.status = SimulationStatusName(run.status);
      if (s.twin_status != SimulationStatus::kCompleted) {
        row.status += std::string(", twin ") + SimulationStatusName(s.twin_status);
      }
      if (run.status != SimulationStatus::kCompleted) row.note = run.message;
      if (s.twin_status != SimulationStatus::kCompleted) row.note += (row.note.empty() ? "" : "; ") + s.twin_message;
      row.rms_mm = s.caused_rms_mm;
      row.peak_mm = s.caused_peak_mm;
      row.settling_s = s.caused_settling_time_s;
      row.slack_events = s.slack_events;
      row.min_tension_n = s.min_tension_n;
      row.winch_rate_peak_m_s = s.winch_rate_peak_m_s;
    }
    ScenarioTrace trace;
    trace.label = controller.label;
    trace.color = controller.color;
    trace.dashed = controller.dashed;
    const SimulationSeries& series = run.series;
    trace.time = series.time;
    trace.error = result.motion ? Eigen::Matrix3Xd(series.ee_position - series.ee_desired) : series.caused;
    if (spec.psd && !result.motion && trace.error.cols() > 0) {
      // The window only (from t₀; the gust from 0), up to the first non-finite sample.
      std::vector<std::vector<double>> axis(3);
      const double from = spec.axis >= 0 ? t0 : 0.0;
      for (Eigen::Index k = 0; k < trace.error.cols(); ++k) {
        if (trace.time[k] < from - 1e-9) continue;
        if (!trace.error.col(k).allFinite()) break;
        for (int a = 0; a < 3; ++a) axis[a].push_back(1000.0 * trace.error(a, k));
      }
      const int segment = static_cast<int>(std::lround(o.psd_segment / o.output_interval));
      if (axis[0].size() >= 4) {
        for (int a = 0; a < 3; ++a) {
          trace.psd.push_back(WelchPsd(axis[a], 1.0 / o.output_interval, segment, o.psd_max_frequency_hz));
        }
      }
    }
    result.traces.push_back(std::move(trace));
  }

  // The linear reference rows of the held hammer (the reductions within the linear model).
  for (ScenarioResult& result : study.scenarios) {
    if (result.key.rfind("hammer_hold_", 0) != 0) continue;
    const int a = result.excited_axis;
    const LinearHammerReference& ref = study.lqr;
    ScenarioRow none, lqr;
    none.controller = "linear_none";
    none.label = "linear model, no control (reference of the LQR row)";
    lqr.controller = "lqr";
    lqr.label = "linear model, full-state LQR (lqr_reference.h)";
    none.linear_model = lqr.linear_model = true;
    none.ran = ref.none_rms_mm.col(a).allFinite();
    none.rms_mm = ref.none_rms_mm.col(a);
    none.peak_mm = ref.none_peak_mm.col(a);
    none.settling_s = ref.none_settling_s.col(a);
    none.reference = static_cast<int>(result.rows.size());
    lqr.ran = ref.solved;
    lqr.note = ref.solved ? "" : ref.message;
    lqr.rms_mm = ref.rms_mm.col(a);
    lqr.peak_mm = ref.peak_mm.col(a);
    lqr.settling_s = ref.settling_s.col(a);
    lqr.reference = none.reference;
    result.rows.push_back(none);
    result.rows.push_back(lqr);
  }
  for (ScenarioResult& result : study.scenarios) ComputeReductions(&result.rows);

  if (!in.start_at_rest.empty()) {
    ScenarioResult rest;
    rest.key = "start_at_rest";
    rest.title = "the seed's start at rest along the circle (the runs of the study above, Fig 9)";
    rest.motion = true;
    rest.rows = in.start_at_rest;
    ComputeReductions(&rest.rows);
    study.scenarios.insert(study.scenarios.begin(), std::move(rest));
  }
  study.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return study;
}

}  // namespace cdpm
