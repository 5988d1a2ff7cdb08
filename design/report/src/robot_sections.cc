#include "robot_sections.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "cdpm/design/number_format.h"
#include "cdpm/design/svg_plot.h"
#include "platform_section.h"

namespace cdpm::detail {
namespace {

std::string Figure(double value, int digits) {
  if (std::isnan(value)) return "n/a";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  return FormatSignificant(value, digits);
}

double Reduction(double without, double with) { return 100.0 * (1.0 - with / without); }

// The worst (least) finite figure of a scan series; NaN when there is none.
double Least(const std::vector<double>& values) {
  double least = std::nan("");
  for (double v : values) {
    if (std::isfinite(v) && !(v >= least)) least = v;
  }
  return least;
}

bool Passed(const RobotStudy& r) {
  if (r.validation.empty()) return false;
  return std::all_of(r.validation.begin(), r.validation.end(), [](const ValidationCheck& c) { return c.passed; });
}

LinePlot ScanPlot(const RobotStudy& r, const std::string& title, const std::string& y_label,
                  const std::string& unit, const std::vector<double>& y, double limit, int width) {
  LinePlot plot;
  plot.title = title;
  plot.width = width;
  plot.x_label = "s (time along the trajectory)";
  plot.x_unit = "s";
  plot.y_label = y_label;
  plot.y_unit = unit;
  plot.y_include_zero = true;
  plot.series.push_back({"interpolated gains, at and between samples", r.scan.s, y, "#0072B2", false});
  if (limit > 0 && std::isfinite(limit) && !r.scan.s.empty()) {
    plot.series.push_back({"validation limit", {r.scan.s.front(), r.scan.s.back()}, {limit, limit}, "#777777", true});
  }
  return plot;
}

}  // namespace

void RenderRobotSections(const std::vector<RobotStudy>& robots, int plot_width, HtmlDocument* doc) {
  if (robots.empty()) return;
  doc->Heading("Beyond the seed: the example robots");
  doc->Paragraph(
      "Each example robot's stored schedule (made by `cdpm-design synthesize` with the targets derived "
      "from the robot, docs/synthesis.md) validated as `cdpm-design validate` does: the closed loop at "
      "and between samples with the nominal configuration recomputed, the robustness variants, and the "
      "nonlinear runs with and without control from rest. Residual vibration: RMS of the EE error over "
      "the second half of the run.");
  for (const RobotStudy& r : robots) {
    doc->Heading("Robot " + (r.robot_name.empty() ? r.schedule_source : r.robot_name), 3);
    if (!r.error.empty()) {
      doc->Paragraph("No figures: " + r.error);
      continue;
    }
    doc->Paragraph("Schedule " + r.schedule_source + ": " + r.description + ". Targets: pi_min = " +
                   Figure(r.participation_min, 4) + ", sigma_min = " + Figure(r.decay_min, 4) +
                   " 1/s, zeta >= " + Figure(r.damping_target, 4) + ". Validation: " +
                   (Passed(r) ? "every check passes." : "FAILED (table below).") +
                   (r.robustness ? "" : " The robustness variants are not run in this report for a rigid platform "
                                        "(`cdpm-design validate --schedule " + r.schedule_source + "` runs them)."));
    if (r.platform) RenderPlatformSection(*r.platform, r.robot_name, r.participation_min, doc);
    doc->Figure(RenderSvgLinePlot(ScanPlot(r, "Min EE damping along the trajectory", "min EE zeta", "",
                                           r.scan.min_ee_damping, r.damping_target, plot_width)),
                r.robot_name + ": min zeta over the EE modes at every sample and between samples");
    doc->Figure(RenderSvgLinePlot(ScanPlot(r, "Min EE decay rate along the trajectory", "min EE sigma", "1/s",
                                           r.scan.min_ee_decay, r.decay_min, plot_width)),
                r.robot_name + ": min sigma over the EE modes at every sample and between samples");
    const Eigen::Vector3d with = ResidualWithSchedule(r), without = ResidualWithoutControl(r);
    std::vector<std::vector<std::string>> rows = {
        {"no control [mm]", Figure(without[0], 4), Figure(without[1], 4), Figure(without[2], 4)},
        {"with the schedule [mm]", Figure(with[0], 4), Figure(with[1], 4), Figure(with[2], 4)},
        {"reduction [%]", Figure(Reduction(without[0], with[0]), 3), Figure(Reduction(without[1], with[1]), 3),
         Figure(Reduction(without[2], with[2]), 3)}};
    doc->Table({"residual EE vibration (RMS, second half)", "x", "y", "z"}, rows,
               r.robot_name + ": residual vibration with and without control (target: at least 50 % less)");
    std::vector<std::vector<std::string>> vrows;
    for (const ValidationCheck& c : r.validation) {
      vrows.push_back({c.name, Figure(c.value, 4) + (c.unit.empty() ? "" : " " + c.unit),
                       CheckRelationSymbol(c.relation), Figure(c.limit, 4), c.passed ? "PASS" : "FAIL", c.detail});
    }
    doc->Table({"check", "value", "", "limit", "result", "detail"}, vrows, r.robot_name + ": validation");
  }
}

nlohmann::json RobotSectionsJson(const std::vector<RobotStudy>& robots) {
  nlohmann::json out = nlohmann::json::array();
  auto number = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
  for (const RobotStudy& r : robots) {
    nlohmann::json failed = nlohmann::json::array();
    for (const ValidationCheck& c : r.validation) {
      if (!c.passed) failed.push_back(c.name);
    }
    const Eigen::Vector3d with = ResidualWithSchedule(r), without = ResidualWithoutControl(r);
    nlohmann::json reduction = nlohmann::json::array();
    for (int i = 0; i < 3; ++i) reduction.push_back(number(Reduction(without[i], with[i])));
    nlohmann::json entry = {{"robot", r.robot_name},
                   {"schedule", r.schedule_source},
                   {"error", r.error.empty() ? nlohmann::json() : nlohmann::json(r.error)},
                   {"participation_min", r.participation_min},
                   {"decay_min", r.decay_min},
                   {"min_ee_damping", number(Least(r.scan.min_ee_damping))},
                   {"min_ee_decay", number(Least(r.scan.min_ee_decay))},
                   {"residual_rms_mm_no_control", {number(without[0]), number(without[1]), number(without[2])}},
                   {"residual_rms_mm_schedule", {number(with[0]), number(with[1]), number(with[2])}},
                   {"residual_reduction_percent", reduction},
                   {"validation", {{"passed", Passed(r)}, {"failed", failed}, {"robustness_run", r.robustness}}}};
    if (r.platform) entry["platform"] = PlatformSectionJson(*r.platform);
    out.push_back(std::move(entry));
  }
  return out;
}

}  // namespace cdpm::detail
