#include "scenario_sections.h"

#include <cmath>
#include <limits>

#include <nlohmann/json.hpp>

#include "cdpm/design/number_format.h"
#include "cdpm/design/svg_plot.h"

namespace cdpm {
namespace detail {
namespace {

const char* kAxes[] = {"x", "y", "z"};
constexpr int kPlotWidth = 960;  // [px] as the study's plots

std::string Fixed(double value, int decimals) {
  if (!std::isfinite(value)) return value > 0 ? "inf" : (value < 0 ? "-inf" : "n/a");
  return FormatFixed(value, decimals);
}

std::string Triple(const Eigen::Vector3d& v, int decimals) {
  return Fixed(v[0], decimals) + " / " + Fixed(v[1], decimals) + " / " + Fixed(v[2], decimals);
}

std::vector<std::vector<std::string>> Rows(const ScenarioResult& s, bool motion) {
  std::vector<std::vector<std::string>> rows;
  for (const ScenarioRow& r : s.rows) {
    std::vector<std::string> row = {rows.empty() ? s.title : "", r.label};  // the title once per scenario
    if (!r.ran) {
      const int values = motion ? 4 : 5;  // the figure columns
      for (int i = 0; i < values; ++i) row.push_back("n/a");
      row.push_back(r.note.empty() ? "not run" : r.note);
      rows.push_back(row);
      continue;
    }
    row.push_back(Triple(r.rms_mm, 3));
    row.push_back(Triple(r.peak_mm, 2));
    if (!motion) row.push_back(Triple(r.settling_s, 2));
    row.push_back(Triple(r.rms_reduction_percent, 1));
    row.push_back(Triple(r.peak_reduction_percent, 1));
    std::string detail = r.linear_model ? "linear model" : r.status;
    if (!r.linear_model) detail += ", slack events " + std::to_string(r.slack_events);
    if (!r.note.empty()) detail += "; " + r.note;
    row.push_back(detail);
    rows.push_back(row);
  }
  return rows;
}

LinePlot Plot(const std::string& title, const std::string& x_label, const std::string& x_unit,
              const std::string& y_label, const std::string& y_unit) {
  LinePlot plot;
  plot.title = title;
  plot.x_label = x_label;
  plot.x_unit = x_unit;
  plot.y_label = y_label;
  plot.y_unit = y_unit;
  plot.width = kPlotWidth;
  return plot;
}

void TimeFigure(HtmlDocument* doc, const ScenarioResult& s, int axis, const std::string& what,
                const std::string& caption) {
  LinePlot plot = Plot(s.title + ": " + what + " " + kAxes[axis], "time", "s", what + " " + kAxes[axis], "mm");
  for (const ScenarioTrace& t : s.traces) {
    if (t.time.empty() || t.error.cols() != static_cast<Eigen::Index>(t.time.size())) continue;
    PlotSeries series{t.label, t.time, std::vector<double>(t.time.size()), t.color, t.dashed};
    for (std::size_t k = 0; k < t.time.size(); ++k) series.y[k] = 1000.0 * t.error(axis, static_cast<Eigen::Index>(k));
    plot.series.push_back(std::move(series));
  }
  if (plot.series.empty()) return;
  doc->Figure(RenderSvgLinePlot(plot), caption);
}

// log10 of a PSD; bins of zero power are breaks.
std::vector<double> Log10(const std::vector<double>& v) {
  std::vector<double> out(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    out[i] = v[i] > 0 ? std::log10(v[i]) : std::numeric_limits<double>::quiet_NaN();
  }
  return out;
}

void PsdFigure(HtmlDocument* doc, const ScenarioResult& s, int axis, const std::string& caption) {
  LinePlot plot = Plot(s.title + ": PSD of the caused EE error " + kAxes[axis], "frequency", "Hz",
                       std::string("log10 PSD ") + kAxes[axis], "log10 mm^2/Hz");
  for (const ScenarioTrace& t : s.traces) {
    if (t.psd.size() != 3) continue;
    plot.series.push_back({t.label, t.psd[axis].frequency_hz, Log10(t.psd[axis].density), t.color, t.dashed});
  }
  if (plot.series.empty()) return;
  std::string detail;
  for (const ScenarioTrace& t : s.traces) {
    if (t.psd.size() == 3) {
      detail = " (Hann window, " + std::to_string(t.psd[axis].segments) + " segment(s), resolution " +
               FormatSignificant(t.psd[axis].resolution_hz, 3) + " Hz)";
      break;
    }
  }
  doc->Figure(RenderSvgLinePlot(plot), caption + detail);
}

void LimitChart(HtmlDocument* doc, const ModeLimitChart& limits) {
  if (limits.modes.empty()) return;
  LinePlot plot = Plot("Damping per mode below 10 Hz at " + limits.where, "mode (index, ascending frequency)", "",
                       "log10 zeta", "");
  plot.height = 380;
  struct Kind {
    const char* label;
    const char* color;
    double offset;
    double ModeLimit::*value;
  };
  const Kind kinds[] = {{"open loop", "#999999", -0.27, &ModeLimit::open_loop_damping},
                        {"with the schedule", "#0072B2", 0.0, &ModeLimit::scheduled_damping},
                        {"best full-state LQR aimed at the mode (effort <= 1 m/s)", "#D55E00", 0.27,
                         &ModeLimit::lqr_best_damping}};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const Kind& kind : kinds) {
    PlotSeries series{kind.label, {}, {}, kind.color, false};
    for (const ModeLimit& m : limits.modes) {
      const double zeta = m.*kind.value;
      if (!(zeta > 0)) continue;
      const double y = std::log10(zeta);
      series.x.insert(series.x.end(), {m.index + kind.offset - 0.12, m.index + kind.offset + 0.12, nan});
      series.y.insert(series.y.end(), {y, y, nan});
    }
    if (!series.x.empty()) plot.series.push_back(std::move(series));
  }
  doc->Figure(RenderSvgLinePlot(plot),
              "Per-mode limit chart (cdpm-design limits, docs/limits-command.md): for every undamped mode below "
              "10 Hz at " + limits.where + ", a short bar at log10 of its damping ratio zeta: open loop, with the "
              "schedule's gains there, and the best a full-state LQR of the same winches reaches when aimed at "
              "that mode alone. EE modes are the last ones (about 4.7, 7.2 and 9.5 Hz); the others are cable "
              "swing modes.");
  std::vector<std::vector<std::string>> rows;
  for (const ModeLimit& m : limits.modes) {
    rows.push_back({std::to_string(m.index), FormatFixed(m.frequency_hz, 3), FormatFixed(m.ee_participation, 3),
                    m.is_ee_mode ? "EE" : "", FormatSignificant(m.open_loop_damping, 3),
                    std::isfinite(m.scheduled_damping) ? FormatSignificant(m.scheduled_damping, 3) : "n/a",
                    std::isfinite(m.lqr_best_damping) ? FormatSignificant(m.lqr_best_damping, 3) : "n/a"});
  }
  doc->Table({"mode", "f [Hz]", "pi", "", "zeta open", "zeta schedule", "zeta LQR best"}, rows,
             "The numbers of the chart");
}

nlohmann::json Num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
nlohmann::json Vec(const Eigen::Vector3d& v) { return {Num(v[0]), Num(v[1]), Num(v[2])}; }

std::string Range(const Eigen::Vector2d& r) {
  if (std::isnan(r[0])) return "-";
  return FormatSignificant(r[0], 4) + " .. " + FormatSignificant(r[1], 4);
}

// A gain block's rows: one per cable, the entries to 4 significant digits.
std::vector<std::vector<std::string>> MatrixRows(const std::string& label, const Eigen::MatrixXd& k) {
  std::vector<std::vector<std::string>> rows;
  for (int i = 0; i < k.rows(); ++i) {
    std::vector<std::string> row = {i == 0 ? label : "", "cable " + std::to_string(i + 1)};
    for (int j = 0; j < k.cols(); ++j) row.push_back(FormatSignificant(k(i, j), 4));
    rows.push_back(row);
  }
  return rows;
}

void GainSections(HtmlDocument* doc, const std::vector<GainBlockSummary>& gains) {
  if (gains.empty()) return;
  doc->Heading("Gains of the schedules", 3);
  std::vector<std::vector<std::string>> rows;
  for (const GainBlockSummary& g : gains) {
    rows.push_back({g.label, g.sensors, std::to_string(g.samples), Range(g.k_t), Range(g.k_a), Range(g.k_v),
                    Range(g.k_l)});
  }
  doc->Table({"schedule", "sensors", "samples", "|K_T|_F", "|K_A|_F", "|K_V|_F", "|K_L|"},
             rows, "The gain blocks along the circle: the range of each block's Frobenius norm over the samples "
                   "(-: the schedule does not measure that sensor); the law is dL/dt = -K_T dT - K_A dT_a - K_V dv "
                   "- K_L dL (rate: K_T, K_A in m/(s N), K_V in m/m, K_L in 1/s; the seed's length law: "
                   "dL = -K_T dT, K_T in m/N; docs/schedule-format.md)");
  for (const GainBlockSummary& g : gains) {
    if (g.first_k_a.size() > 0) {
      doc->Table({"schedule", "row", "dT_a,1", "dT_a,2", "dT_a,3", "dT_a,4"}, MatrixRows(g.label, g.first_k_a),
                 g.label + ": K_A (anchor-end tensions) at the first sample");
    }
    if (g.first_k_v.size() > 0) {
      doc->Table({"schedule", "row", "dv_x", "dv_y", "dv_z"}, MatrixRows(g.label, g.first_k_v),
                 g.label + ": K_V (EE velocity) at the first sample");
    }
  }
}

void SensorSetSection(HtmlDocument* doc, const SensorSetComparison& c) {
  if (c.rows.empty()) {
    if (!c.where.empty()) doc->Paragraph("Sensor sets: " + c.where);
    return;
  }
  doc->Heading("Sensor sets against the full-state LQR bound (linear model)", 3);
  std::vector<std::vector<std::string>> rows;
  for (const SensorSetRow& r : c.rows) {
    std::string status = r.start_status.empty() ? "" : r.start_status + " / " + r.hold_status;
    if (!std::isnan(r.start_min_ee_damping)) {
      status += ", min EE zeta " + Fixed(r.start_min_ee_damping, 3) + " / " + Fixed(r.hold_min_ee_damping, 3);
    }
    if (!r.stable) status += ", NOT STABLE";
    rows.push_back({r.label, Triple(r.start_residual_mm, 3), Triple(r.hammer_rms_mm, 3),
                    Triple(r.hammer_settling_s, 2), Triple(r.gust_rms_mm, 3), status});
  }
  doc->Table({"feedback", "start at rest: residual RMS x/y/z [mm] (t >= 5 s)", "hammer 2 N s: 10 s RMS x/y/z [mm]",
              "hammer settling x/y/z [s]", "gust 5 N, 2 Hz, 60 s: RMS x/y/z [mm]", "designs (start / hold)"},
             rows, c.where + "; each sensor set's min-vibration design (floors zeta >= 0.3, sigma >= 0.5 1/s; "
                             "the start's with its tension weight) against no control and the full-state LQR "
                             "of the same winch rates (docs/synthesis.md, \"Sensor sets against the LQR bound on the "
                             "targets\")");
}

}  // namespace

void RenderScenarioSections(HtmlDocument* doc, const ScenarioStudy& study) {
  if (study.empty()) return;
  doc->Heading("Scenarios: starts, hammer, payload, gust (model.md §11)");
  for (const auto& note : study.notes) doc->Paragraph(note);

  std::vector<std::vector<std::string>> motion, disturbed;
  for (const ScenarioResult& s : study.scenarios) {
    auto rows = Rows(s, s.motion);
    auto& into = s.motion ? motion : disturbed;
    into.insert(into.end(), rows.begin(), rows.end());
  }
  if (!motion.empty()) {
    doc->Table({"scenario", "controller", "residual RMS e x/y/z [mm] (t >= 5 s)", "max |e| x/y/z [mm]",
                "RMS reduction [%]", "max reduction [%]", "run"},
               motion,
               "Motion scenarios: the EE error e = x_EE - p(t); reductions 100 (1 - c/u) against the no-control "
               "run of the same start and IK (the start at rest repeats the study's runs above)");
  }
  if (!disturbed.empty()) {
    doc->Table({"scenario", "controller", "caused RMS x/y/z [mm]", "caused peak x/y/z [mm]",
                "settling time x/y/z [s]", "RMS reduction [%]", "peak reduction [%]", "run"},
               disturbed,
               "Disturbance scenarios: the vibration caused, disturbed run minus its undisturbed twin "
               "(docs/simulate-command.md), over the window from the disturbance to the end; settling: the last "
               "instant beyond 5 % of the peak (the window's length: never settled); reductions 100 (1 - c/u) "
               "against no control (the linear model's LQR row against the linear model without control)");
  }

  for (const ScenarioResult& s : study.scenarios) {
    if (s.traces.empty()) continue;
    if (s.motion) {
      for (int a = 0; a < 3; ++a) TimeFigure(doc, s, a, "EE error", s.title + ": EE error " + kAxes[a] + ".");
    } else if (s.excited_axis >= 0) {
      TimeFigure(doc, s, s.excited_axis, "caused EE error",
                 s.title + ": the EE error caused (disturbed minus twin) along " + kAxes[s.excited_axis] + ".");
    } else {
      for (int a = 0; a < 3; ++a) {
        TimeFigure(doc, s, a, "caused EE error", s.title + ": the EE error caused along " + kAxes[a] + ".");
      }
    }
  }
  doc->Heading("Spectra of the caused EE error", 3);
  for (const ScenarioResult& s : study.scenarios) {
    if (s.traces.empty() || s.traces.front().psd.empty()) continue;
    if (s.excited_axis >= 0) {
      PsdFigure(doc, s, s.excited_axis, s.title + ": one-sided PSD along the hit axis over the window");
    } else {
      for (int a = 0; a < 3; ++a) PsdFigure(doc, s, a, s.title + ": one-sided PSD along " + std::string(kAxes[a]));
    }
  }
  GainSections(doc, study.gains);
  SensorSetSection(doc, study.sensor_sets);
  doc->Heading("What winch control can reach, per mode", 3);
  for (const auto& note : study.limits.notes) doc->Paragraph("Limits: " + note);
  LimitChart(doc, study.limits);
}

}  // namespace detail

std::string ScenarioStudyJson(const ScenarioStudy& study) {
  using detail::Num;
  using detail::Vec;
  nlohmann::json scenarios = nlohmann::json::object();
  for (const ScenarioResult& s : study.scenarios) {
    nlohmann::json rows = nlohmann::json::array();
    for (const ScenarioRow& r : s.rows) {
      rows.push_back({{"controller", r.controller},
                      {"label", r.label},
                      {"ran", r.ran},
                      {"linear_model", r.linear_model},
                      {"status", r.status},
                      {"note", r.note},
                      {"rms_mm", Vec(r.rms_mm)},
                      {"peak_mm", Vec(r.peak_mm)},
                      {"settling_time_s", Vec(r.settling_s)},
                      {"reference", r.reference >= 0 ? nlohmann::json(s.rows[r.reference].controller) : nlohmann::json(nullptr)},
                      {"rms_reduction_percent", Vec(r.rms_reduction_percent)},
                      {"peak_reduction_percent", Vec(r.peak_reduction_percent)},
                      {"slack_events", r.slack_events},
                      {"min_tension_n", Num(r.min_tension_n)},
                      {"winch_rate_peak_m_s", Num(r.winch_rate_peak_m_s)}});
    }
    scenarios[s.key] = {{"title", s.title}, {"motion", s.motion}, {"rows", rows}};
  }
  nlohmann::json modes = nlohmann::json::array();
  for (const ModeLimit& m : study.limits.modes) {
    modes.push_back({{"index", m.index},
                     {"frequency_hz", m.frequency_hz},
                     {"ee_participation", m.ee_participation},
                     {"is_ee_mode", m.is_ee_mode},
                     {"open_loop_damping", Num(m.open_loop_damping)},
                     {"scheduled_damping", Num(m.scheduled_damping)},
                     {"lqr_best_damping", Num(m.lqr_best_damping)}});
  }
  nlohmann::json gains = nlohmann::json::array();
  for (const GainBlockSummary& g : study.gains) {
    auto range = [](const Eigen::Vector2d& r) { return nlohmann::json{Num(r[0]), Num(r[1])}; };
    auto matrix = [](const Eigen::MatrixXd& k) {
      nlohmann::json rows = nlohmann::json::array();
      for (int i = 0; i < k.rows(); ++i) {
        nlohmann::json row = nlohmann::json::array();
        for (int j = 0; j < k.cols(); ++j) row.push_back(Num(k(i, j)));
        rows.push_back(row);
      }
      return rows;
    };
    gains.push_back({{"label", g.label}, {"sensors", g.sensors}, {"samples", g.samples},
                     {"k_t_norm", range(g.k_t)}, {"k_a_norm", range(g.k_a)}, {"k_v_norm", range(g.k_v)},
                     {"k_l_norm", range(g.k_l)}, {"first_k_a", matrix(g.first_k_a)},
                     {"first_k_v", matrix(g.first_k_v)}});
  }
  nlohmann::json sets = nlohmann::json::array();
  for (const SensorSetRow& r : study.sensor_sets.rows) {
    sets.push_back({{"key", r.key}, {"label", r.label}, {"start_status", r.start_status},
                    {"hold_status", r.hold_status}, {"start_min_ee_damping", Num(r.start_min_ee_damping)},
                    {"hold_min_ee_damping", Num(r.hold_min_ee_damping)}, {"stable", r.stable},
                    {"start_residual_mm", Vec(r.start_residual_mm)}, {"hammer_rms_mm", Vec(r.hammer_rms_mm)},
                    {"hammer_settling_s", Vec(r.hammer_settling_s)}, {"gust_rms_mm", Vec(r.gust_rms_mm)}});
  }
  const LinearHammerReference& l = study.lqr;
  const nlohmann::json root = {
      {"controllers", study.controllers},
      {"scenarios", scenarios},
      {"lqr_reference", {{"solved", l.solved},
                         {"message", l.message},
                         {"structural_beta_s", l.structural_beta},
                         {"impulse_cost", Vec(l.impulse_cost)},
                         {"h2_cost", Num(l.h2_cost)}}},
      {"mode_limits", {{"where", study.limits.where}, {"modes", modes}}},
      {"gains", gains},
      {"sensor_sets", {{"where", study.sensor_sets.where}, {"rows", sets}}},
      {"notes", study.notes},
      {"wall_time_s", study.wall_time_s}};
  return root.dump();
}

}  // namespace cdpm
