#include "cdpm/design/study_report.h"

#include <cmath>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "cdpm/design/html_document.h"
#include "cdpm/design/number_format.h"
#include "cdpm/design/svg_plot.h"
#include "cdpm/runtime/input_error.h"
#include "json/json_field.h"
#include "robot_sections.h"
#include "scenario_sections.h"

namespace cdpm {
namespace {

const char* kAxes[] = {"x", "y", "z"};
constexpr int kPlotWidth = 960;  // [px] the page's text width
const char* kCableColors[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9"};

// FormatFixed, but "inf", "-inf" or "n/a" (NaN) for a figure that a failed run leaves non-finite.
std::string Fixed(double value, int decimals) {
  if (!std::isfinite(value)) return value > 0 ? "inf" : (value < 0 ? "-inf" : "n/a");
  return FormatFixed(value, decimals);
}

std::vector<double> Row(const Eigen::MatrixXd& m, int row, double scale = 1.0) {
  std::vector<double> out(m.cols());
  for (Eigen::Index k = 0; k < m.cols(); ++k) out[k] = scale * m(row, k);
  return out;
}

LinePlot TimePlot(const std::string& title, const std::string& y_label, const std::string& y_unit) {
  LinePlot plot;
  plot.title = title;
  plot.x_label = "time";
  plot.x_unit = "s";
  plot.y_label = y_label;
  plot.y_unit = y_unit;
  plot.width = kPlotWidth;
  return plot;
}

std::vector<const StudyRun*> Runs(const StudyInputs& in) {
  std::vector<const StudyRun*> runs;
  for (const StudyRun* r : {&in.uncontrolled_seed, &in.paper, &in.uncontrolled_ours, &in.ours}) {
    if (!r->result.series.time.empty()) runs.push_back(r);
  }
  return runs;
}

// One plot per axis of a 3 × K quantity of every run: value(series, axis, k).
template <typename Value>
void AxisFigures(HtmlDocument* doc, const StudyInputs& in, const std::string& what,
                 const std::string& unit, const char* const axis_names[3], const std::string& caption,
                 Value value) {
  for (int axis = 0; axis < 3; ++axis) {
    LinePlot plot = TimePlot(what + " " + axis_names[axis], what + " " + axis_names[axis], unit);
    for (const StudyRun* run : Runs(in)) {
      const SimulationSeries& s = run->result.series;
      PlotSeries series{run->label, s.time, {}, run->color, run->dashed};
      series.y.resize(s.time.size());
      for (std::size_t k = 0; k < s.time.size(); ++k) series.y[k] = value(s, axis, static_cast<Eigen::Index>(k));
      plot.series.push_back(std::move(series));
    }
    doc->Figure(RenderSvgLinePlot(plot), caption + ": " + axis_names[axis] + ".");
  }
}

std::vector<std::string> VectorRow(const std::string& name, const Eigen::Vector3d& v, int decimals) {
  return {name, Fixed(v[0], decimals), Fixed(v[1], decimals), Fixed(v[2], decimals)};
}

}  // namespace

Eigen::Vector3d ReductionPercent(const Eigen::Vector3d& uncontrolled, const Eigen::Vector3d& controlled) {
  Eigen::Vector3d r;
  for (int i = 0; i < 3; ++i) r[i] = 100.0 * (1.0 - controlled[i] / uncontrolled[i]);
  return r;
}

std::string RenderStudyReport(const StudyInputs& in, const SeedFigures& seed) {
  HtmlDocument doc("CDPM vibration damping: the seed's study reproduced, side by side");
  const int N = in.robot.num_cables();

  doc.Heading("Set-up and assumptions");
  doc.Paragraph(
      "Robot: the seed's paper case (" + std::to_string(N) + " cables, m = " + FormatSignificant(in.robot.ee_mass, 4) +
      " kg, EA = " + FormatSignificant(in.robot.cables[0].axial_stiffness, 4) + " N, rho = " +
      FormatSignificant(in.robot.cables[0].mass_per_length, 4) + " kg/m, n = " +
      std::to_string(in.robot.elements_per_cable) + " elements per cable). Trajectory: " +
      in.trajectory_description + ".");
  doc.Paragraph(
      "Geometry assumptions (this project's, model.md §1): the seed gives neither the anchors' "
      "placement nor the circle's centre. Here the anchors are at the top corners of a 40 x 30 x 10 m "
      "box, A1 = (20, 15, 10), A2 = (-20, 15, 10), A3 = (-20, -15, 10), A4 = (20, -15, 10) m, and the "
      "circle is centred 10 m below their plane. Our numbers are therefore comparable with the seed's "
      "in kind, not digit for digit.");
  doc.Paragraph("Our schedule: " + in.schedule_source + ".");
  for (const auto& note : in.notes) doc.Paragraph(note);

  // The comparison table.
  doc.Heading("The seed's figures next to ours");
  const Eigen::Vector3d seed_max_red = ReductionPercent(seed.max_uncontrolled_mm, seed.max_controlled_mm);
  std::vector<std::vector<std::string>> rows = {
      VectorRow("seed: max |EE error| without control [mm]", seed.max_uncontrolled_mm, 2),
      VectorRow("seed: max |EE error| with its controller [mm]", seed.max_controlled_mm, 2),
      VectorRow("seed: max amplitude reduction [%] (from its maxima)", seed_max_red, 1),
      VectorRow("seed: mean amplitude reduction [%]", seed.mean_reduction_percent, 1)};
  auto add_pair = [&](const std::string& setup, const StudyRun& none, const StudyRun& ctrl) {
    if (none.result.summary.steps == 0) return;
    const SimulationSummary& u = none.result.summary;
    const SimulationSummary& c = ctrl.result.summary;
    rows.push_back(VectorRow(setup + ": max |EE error| without control [mm]", u.ee_error_max_mm, 2));
    if (c.steps == 0) {  // the controlled run is missing (the notes say why)
      rows.push_back({setup + ": with " + ctrl.label, "n/a", "n/a", "n/a"});
      return;
    }
    rows.push_back(VectorRow(setup + ": max |EE error| with " + ctrl.label + " [mm]", c.ee_error_max_mm, 2));
    rows.push_back(VectorRow(setup + ": max amplitude reduction [%]",
                             ReductionPercent(u.ee_error_max_mm, c.ee_error_max_mm), 1));
    rows.push_back(VectorRow(setup + ": mean amplitude reduction [%]",
                             ReductionPercent(u.ee_error_mean_mm, c.ee_error_mean_mm), 1));
  };
  add_pair("this model, seed's set-up", in.uncontrolled_seed, in.paper);
  add_pair("this model, ours", in.uncontrolled_ours, in.ours);
  doc.Table({"", "x", "y", "z"}, rows,
            "Max and mean EE amplitude, per axis (EE position minus desired, same start at rest)");
  doc.Paragraph(
      "Reductions are relative to the uncontrolled run of the same inverse kinematics and start: "
      "the seed's set-up uses its massless IK (so its EE error includes the static sag offset), ours "
      "the sag-compensated IK. The original target: at least 80 % on every axis, max and mean, and better "
      "than the seed's reductions.");

  // Every run in full.
  std::vector<std::vector<std::string>> metrics;
  for (const StudyRun* run : {&in.uncontrolled_seed, &in.paper, &in.uncontrolled_ours, &in.ours}) {
    if (run->result.summary.steps == 0) continue;
    const SimulationSummary& s = run->result.summary;
    auto v3 = [](const Eigen::Vector3d& v, int d) {
      return Fixed(v[0], d) + " / " + Fixed(v[1], d) + " / " + Fixed(v[2], d);
    };
    metrics.push_back({run->label, v3(s.ee_error_max_mm, 2), v3(s.ee_error_mean_mm, 2),
                       v3(s.ee_error_rms_mm, 2), v3(s.ee_velocity_error_max_mm_s, 1),
                       v3(s.cable1_midpoint_range_mm, 1), Fixed(s.min_tension_n, 1),
                       std::to_string(s.slack_events), FormatSignificant(s.winch_offset_peak_m * 1000, 4),
                       FormatSignificant(s.winch_rate_peak_m_s * 1000, 4), Fixed(s.real_time_factor, 1)});
  }
  doc.Table({"run", "max |e| x/y/z [mm]", "mean |e| [mm]", "RMS e [mm]", "max |e_v| [mm/s]",
             "cable-1 midpoint range axial/lateral/normal [mm]", "min tension [N]", "slack events",
             "peak |dL| [mm]", "peak |dL/dt| [mm/s]", "real-time factor"},
            metrics, "Every simulated run (10 s unless stated)");

  // Figs 7–8: the nominal configuration along the trajectory.
  doc.Heading("Nominal lengths and tensions along the trajectory (the seed's Figs 7-8)");
  if (!in.nominal_time.empty()) {
    LinePlot lengths = TimePlot("Unstressed cable lengths (sag-compensated IK)", "L", "m");
    LinePlot difference = TimePlot("Sag compensation: L(sag IK) - L(massless IK)", "delta L", "mm");
    LinePlot tensions = TimePlot("EE-end cable tensions", "T", "N");
    for (int i = 0; i < N; ++i) {
      const std::string cable = "cable " + std::to_string(i + 1);
      const char* color = kCableColors[i % 6];
      lengths.series.push_back({cable, in.nominal_time, Row(in.lengths_sag, i), color, false});
      if (in.lengths_massless.cols() == in.lengths_sag.cols()) {
        difference.series.push_back({cable, in.nominal_time,
                                     Row(in.lengths_sag - in.lengths_massless, i, 1000.0), color, false});
      }
      tensions.series.push_back({cable + " (sag IK)", in.nominal_time, Row(in.tensions_sag, i), color, false});
      if (in.tensions_massless.cols() == in.tensions_sag.cols()) {
        tensions.series.push_back({cable + " (massless IK)", in.nominal_time, Row(in.tensions_massless, i), color, true});
      }
    }
    doc.Figure(RenderSvgLinePlot(lengths), "Fig 7: unstressed lengths L_i(t) from the sag-compensated IK");
    if (!difference.series.empty()) {
      doc.Figure(RenderSvgLinePlot(difference),
                 "Fig 7b: how much shorter/longer the sag-compensated lengths are than the seed's massless ones");
    }
    tensions.height = 380;
    doc.Figure(RenderSvgLinePlot(tensions), "Fig 8: EE-end tensions along the circle (solid: sag IK, dashed: massless IK)");
  }

  // Figs 9–11: the runs.
  doc.Heading("EE vibration (the seed's Fig 9)");
  AxisFigures(&doc, in, "EE error", "mm", kAxes, "Fig 9: EE position minus desired position, same start at rest",
              [](const SimulationSeries& s, int a, Eigen::Index k) {
                return 1000.0 * (s.ee_position(a, k) - s.ee_desired(a, k));
              });
  doc.Heading("EE velocity error (the seed's Fig 10)");
  AxisFigures(&doc, in, "EE velocity error", "mm/s", kAxes, "Fig 10: EE velocity minus desired velocity (the circle starts at full speed from rest)",
              [](const SimulationSeries& s, int a, Eigen::Index k) {
                return 1000.0 * (s.ee_velocity(a, k) - s.ee_velocity_desired(a, k));
              });
  doc.Heading("Cable-1 midpoint vibration (the seed's Fig 11)");
  const char* local[] = {"axial", "lateral", "normal"};
  AxisFigures(&doc, in, "cable-1 midpoint", "mm", local,
              "Fig 11: middle of cable 1 minus the middle of its chord, in the cable's frame "
              "(axial along the chord, lateral horizontal, normal upward; includes the static sag)",
              [](const SimulationSeries& s, int a, Eigen::Index k) { return 1000.0 * s.cable1_midpoint(a, k); });

  // Winch effort.
  doc.Heading("Winch effort");
  for (const StudyRun* run : {&in.paper, &in.ours}) {
    const SimulationSeries& s = run->result.series;
    if (s.time.empty()) continue;
    LinePlot plot = TimePlot("Winch offset dL, " + run->label, "dL", "mm");
    for (int i = 0; i < N && i < s.delta_length.rows(); ++i) {
      plot.series.push_back({"cable " + std::to_string(i + 1), s.time, Row(s.delta_length, i, 1000.0),
                             kCableColors[i % 6], false});
    }
    doc.Figure(RenderSvgLinePlot(plot), "Winch length offsets commanded by " + run->label);
  }

  // Damping along the trajectory.
  doc.Heading("Min EE damping along the trajectory");
  if (!in.ours_scan.s.empty()) {
    LinePlot plot;
    plot.title = "Min damping ratio of the EE modes (linearised closed loop)";
    plot.width = kPlotWidth;
    plot.x_label = "s (time along the trajectory)";
    plot.x_unit = "s";
    plot.y_label = "min EE zeta";
    plot.y_include_zero = true;
    plot.series.push_back({in.ours.label + ", interpolated gains", in.ours_scan.s, in.ours_scan.min_ee_damping,
                           in.ours.color, false});
    if (!in.paper_damping_s.empty()) {
      plot.series.push_back({in.paper.label, in.paper_damping_s, in.paper_damping,
                             in.paper.color, true});
    }
    if (in.damping_target > 0 && std::isfinite(in.damping_target)) {
      plot.series.push_back({"validation limit", {in.ours_scan.s.front(), in.ours_scan.s.back()},
                             {in.damping_target, in.damping_target}, "#777777", true});
    }
    doc.Figure(RenderSvgLinePlot(plot),
               "Min zeta over the EE modes (participation >= pi_min) at every sample and between samples, "
               "nominal configuration recomputed");
  }

  detail::RenderScenarioSections(&doc, in.scenarios);

  // Validation.
  if (!in.validation.empty()) {
    doc.Heading("Validation of our schedule (cdpm-design validate)");
    std::vector<std::vector<std::string>> vrows;
    for (const auto& c : in.validation) {
      vrows.push_back({c.name, FormatSignificant(c.value, 4) + (c.unit.empty() ? "" : " " + c.unit),
                       CheckRelationSymbol(c.relation), FormatSignificant(c.limit, 4),
                       c.passed ? "PASS" : "FAIL", c.detail});
    }
    doc.Table({"check", "value", "", "limit", "result", "detail"}, vrows);
  }
  detail::RenderRobotSections(in.robots, kPlotWidth, &doc);
  if (!in.timings_s.empty()) {
    std::vector<std::vector<std::string>> trows;
    for (const auto& [stage, seconds] : in.timings_s) trows.push_back({stage, FormatFixed(seconds, 2)});
    doc.Table({"stage", "wall time [s]"}, trows, "How long this report took");
  }
  return doc.Render();
}

namespace {

nlohmann::json Vec(const Eigen::Vector3d& v) { return {v[0], v[1], v[2]}; }

nlohmann::json RunJson(const StudyRun& run) {
  const SimulationSummary& s = run.result.summary;
  return {{"label", run.label},
          {"ee_error_max_mm", Vec(s.ee_error_max_mm)},
          {"ee_error_mean_mm", Vec(s.ee_error_mean_mm)},
          {"ee_error_rms_mm", Vec(s.ee_error_rms_mm)},
          {"ee_velocity_error_max_mm_s", Vec(s.ee_velocity_error_max_mm_s)},
          {"cable1_midpoint_max_mm", Vec(s.cable1_midpoint_max_mm)},
          {"cable1_midpoint_range_mm", Vec(s.cable1_midpoint_range_mm)},
          {"min_tension_n", s.min_tension_n},
          {"slack_events", s.slack_events},
          {"winch_offset_peak_m", s.winch_offset_peak_m},
          {"winch_rate_peak_m_s", s.winch_rate_peak_m_s},
          {"wall_time_s", s.wall_time_s}};
}

nlohmann::json Reductions(const StudyRun& none, const StudyRun& controlled) {
  return {{"max_percent", Vec(ReductionPercent(none.result.summary.ee_error_max_mm,
                                               controlled.result.summary.ee_error_max_mm))},
          {"mean_percent", Vec(ReductionPercent(none.result.summary.ee_error_mean_mm,
                                                controlled.result.summary.ee_error_mean_mm))}};
}

}  // namespace

std::string StudySummaryJson(const StudyInputs& in, const SeedFigures& seed) {
  bool validation_passed = !in.validation.empty();
  nlohmann::json failed = nlohmann::json::array();
  for (const auto& c : in.validation) {
    validation_passed = validation_passed && c.passed;
    if (!c.passed) failed.push_back(c.name);
  }
  nlohmann::json timings = nlohmann::json::object();
  for (const auto& [stage, seconds] : in.timings_s) timings[stage] = seconds;
  nlohmann::json root = {
      {"schedule_source", in.schedule_source},
      {"seed", {{"max_uncontrolled_mm", Vec(seed.max_uncontrolled_mm)},
                {"max_controlled_mm", Vec(seed.max_controlled_mm)},
                {"mean_reduction_percent", Vec(seed.mean_reduction_percent)}}},
      {"runs", {{"uncontrolled_seed_setup", RunJson(in.uncontrolled_seed)},
                {"paper", RunJson(in.paper)},
                {"uncontrolled_ours", RunJson(in.uncontrolled_ours)},
                {"ours", RunJson(in.ours)}}},
      {"reductions", {{"paper", Reductions(in.uncontrolled_seed, in.paper)},
                      {"ours", Reductions(in.uncontrolled_ours, in.ours)}}},
      {"validation", {{"passed", validation_passed}, {"failed", failed}}},
      {"robots", detail::RobotSectionsJson(in.robots)},
      {"timings_s", timings}};
  if (!in.scenarios.empty()) root["scenarios"] = nlohmann::json::parse(ScenarioStudyJson(in.scenarios));
  return root.dump(2) + "\n";
}

std::string WriteStudyReport(const std::string& directory, const StudyInputs& inputs,
                             const SeedFigures& seed) {
  std::error_code error;
  std::filesystem::create_directories(directory, error);
  if (error) throw InputError(directory + ": cannot create the report directory: " + error.message());
  const std::string index = (std::filesystem::path(directory) / "index.html").string();
  detail::WriteFileAtomically(index, RenderStudyReport(inputs, seed));
  detail::WriteFileAtomically((std::filesystem::path(directory) / "summary.json").string(),
                              StudySummaryJson(inputs, seed));
  return index;
}

}  // namespace cdpm
