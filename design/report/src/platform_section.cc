#include "platform_section.h"

#include <cmath>
#include <vector>

#include "cdpm/design/number_format.h"

namespace cdpm::detail {
namespace {

std::string Figure(double value, int digits) {
  if (std::isnan(value)) return "n/a";
  return FormatSignificant(value, digits);
}

std::string Triple(const Eigen::Vector3d& v, int digits) {
  return "(" + Figure(v.x(), digits) + ", " + Figure(v.y(), digits) + ", " + Figure(v.z(), digits) + ")";
}

nlohmann::json Json3(const Eigen::Vector3d& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }

// One row per run and measure: x, y, z of max and RMS.
std::vector<std::string> ErrorRow(const std::string& label, const Eigen::Vector3d& max, const Eigen::Vector3d& rms) {
  return {label, Figure(max.x(), 3), Figure(max.y(), 3), Figure(max.z(), 3), Figure(rms.x(), 3), Figure(rms.y(), 3),
          Figure(rms.z(), 3)};
}

}  // namespace

void RenderPlatformSection(const PlatformStudy& p, const std::string& robot, double participation_min,
                           HtmlDocument* doc) {
  doc->Paragraph("Rigid platform: open-loop modes at the sample s = " + Figure(p.modes_s, 4) + " s, G at " +
                 Triple(p.modes_position, 4) + " m, orientation " + Triple(p.modes_rotation_vector, 3) +
                 " rad (the trajectory's pose there with its inertial terms, the schedule's IK; `cdpm-design "
                 "modes --schedule F --s S` prints all of them). EE modes: platform share of the kinetic energy "
                 ">= pi_min = " + Figure(participation_min, 3) + ".");
  std::vector<std::vector<std::string>> modes;
  for (std::size_t j = 0; j < p.frequencies_hz.size(); ++j) {
    modes.push_back({std::to_string(j + 1), Figure(p.frequencies_hz[j], 4), Figure(p.participation[j], 3),
                     Figure(p.participation_rotational[j], 3), p.participation[j] >= participation_min ? "EE" : ""});
  }
  doc->Table({"mode", "frequency [Hz]", "platform share", "of it rotational", ""}, modes,
             robot + ": modes at s = " + Figure(p.modes_s, 4) + " s");
  std::vector<std::vector<std::string>> samples;
  for (const PlatformStudy::Sample& s : p.samples) {
    samples.push_back({Figure(s.s, 4), Figure(s.min_ee_damping, 4), Figure(s.min_ee_decay, 4),
                       Figure(s.spectral_abscissa, 3), Figure(s.k_t_max, 3),
                       "[" + Figure(s.k_l_min, 3) + ", " + Figure(s.k_l_max, 3) + "]"});
  }
  doc->Table({"s [s]", "min EE zeta", "min EE sigma [1/s]", "spectral abscissa [1/s]", "max |K_T|", "K_L [1/s]"},
             samples, robot + ": the schedule per sample (zeta and abscissa as recorded, sigma recomputed by the "
                              "validation; K_T in (m/s)/N)");
  if (!p.simulated) return;
  doc->Table({"run", "max x", "max y", "max z", "RMS x", "RMS y", "RMS z"},
             {ErrorRow("position, no control [mm]", p.uncontrolled.ee_error_max_mm, p.uncontrolled.ee_error_rms_mm),
              ErrorRow("position, with the schedule [mm]", p.scheduled.ee_error_max_mm, p.scheduled.ee_error_rms_mm),
              ErrorRow("orientation, no control [mrad]", p.uncontrolled.ee_orientation_error_max_mrad,
                       p.uncontrolled.ee_orientation_error_rms_mrad),
              ErrorRow("orientation, with the schedule [mrad]", p.scheduled.ee_orientation_error_max_mrad,
                       p.scheduled.ee_orientation_error_rms_mrad)},
             robot + ": the nonlinear runs from rest over the whole trajectory (G's position error and the "
                     "rotation vector of R_des^T R), with and without control");
}

nlohmann::json PlatformSectionJson(const PlatformStudy& p) {
  nlohmann::json samples = nlohmann::json::array();
  for (const PlatformStudy::Sample& s : p.samples) {
    samples.push_back({{"s", s.s},
                       {"min_ee_damping", s.min_ee_damping},
                       {"min_ee_decay", std::isfinite(s.min_ee_decay) ? nlohmann::json(s.min_ee_decay) : nlohmann::json()},
                       {"spectral_abscissa", s.spectral_abscissa},
                       {"k_t_max_abs", s.k_t_max},
                       {"k_l_range", {s.k_l_min, s.k_l_max}}});
  }
  nlohmann::json out = {{"modes",
                         {{"s", p.modes_s},
                          {"position", Json3(p.modes_position)},
                          {"rotation_vector", Json3(p.modes_rotation_vector)},
                          {"frequencies_hz", p.frequencies_hz},
                          {"participation", p.participation},
                          {"participation_rotational", p.participation_rotational}}},
                        {"samples", samples}};
  if (p.simulated) {
    const auto run = [](const SimulationSummary& s) {
      return nlohmann::json{{"ee_error_max_mm", Json3(s.ee_error_max_mm)},
                            {"ee_error_rms_mm", Json3(s.ee_error_rms_mm)},
                            {"ee_orientation_error_max_mrad", Json3(s.ee_orientation_error_max_mrad)},
                            {"ee_orientation_error_rms_mrad", Json3(s.ee_orientation_error_rms_mrad)}};
    };
    out["simulation"] = {{"no_control", run(p.uncontrolled)}, {"schedule", run(p.scheduled)}};
  }
  return out;
}

}  // namespace cdpm::detail
