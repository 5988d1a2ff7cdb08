// The simulation's files (docs/simulate-command.md): summary.json, timeseries.csv, both written
// atomically into the output directory, the summary naming the series it belongs to.
#include <cinttypes>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "cdpm/design/simulation.h"
#include "cdpm/runtime/input_error.h"
#include "json/json_field.h"

namespace cdpm {

namespace {

// "fnv1a64:<16 hex digits>" of the bytes: the series' checksum in summary.json.
std::string Fnv1a64(const std::string& bytes) {
  std::uint64_t hash = 14695981039346656037ull;
  for (const unsigned char c : bytes) hash = (hash ^ c) * 1099511628211ull;
  char text[32];
  std::snprintf(text, sizeof text, "fnv1a64:%016" PRIx64, hash);
  return text;
}

}  // namespace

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
  if (s.platform) {  // docs/simulate-command.md, "Rigid platforms"
    j["ee_orientation_error_max_mrad"] = vec3(s.ee_orientation_error_max_mrad);
    j["ee_orientation_error_mean_mrad"] = vec3(s.ee_orientation_error_mean_mrad);
    j["ee_orientation_error_rms_mrad"] = vec3(s.ee_orientation_error_rms_mrad);
  }
  j["cable1_midpoint_max_mm"] = vec3(s.cable1_midpoint_max_mm);
  j["cable1_midpoint_range_mm"] = vec3(s.cable1_midpoint_range_mm);
  j["min_tension_n"] = s.min_tension_n;
  j["cable_tension_min_n"] = vec(s.tension_min_n);
  j["cable_tension_max_n"] = vec(s.tension_max_n);
  j["slack_events"] = s.slack_events;
  j["slack_events_per_cable"] = s.slack_events_per_cable;
  j["slack_cables"] = s.slack_cables;
  j["winch_command_peak"] = s.winch_command_peak;
  j["winch_command_unit"] = s.actuator == ActuatorKind::kLength ? "m" : "m/s";
  j["winch_offset_peak_mm"] = kMm * s.winch_offset_peak_m;
  j["winch_rate_peak_mm_s"] = kMm * s.winch_rate_peak_m_s;
  j["controller"] = s.controller;
  j["actuator"] = s.actuator ? ActuatorKindName(*s.actuator) : "";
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
  j["status"] = SimulationStatusName(s.status);
  j["message"] = s.message;
  j["setup_time_s"] = s.setup_time_s;
  j["wall_time_s"] = s.wall_time_s;
  j["real_time_factor"] = s.real_time_factor;
  if (!s.disturbances.empty()) {  // docs/simulate-command.md, "Disturbances"
    j["disturbances"] = s.disturbances;
    j["disturbance_window_s"] = std::vector<double>{s.disturbance_window_start_s, s.disturbance_window_end_s};
    j["caused_rms_mm"] = vec3(s.caused_rms_mm);
    j["caused_peak_mm"] = vec3(s.caused_peak_mm);
    j["caused_settling_time_s"] = vec3(s.caused_settling_time_s);
    j["caused_settled"] = s.caused_settled;
    j["twin_status"] = SimulationStatusName(s.twin_status);
    j["twin_message"] = s.twin_message;
  }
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
  const bool platform = s.ee_orientation_error.cols() > 0 &&
                        static_cast<std::size_t>(s.ee_orientation_error.cols()) == s.time.size();
  if (platform) {
    out << ",ee_rotation_x_mrad,ee_rotation_y_mrad,ee_rotation_z_mrad,"
           "ee_orientation_error_x_mrad,ee_orientation_error_y_mrad,ee_orientation_error_z_mrad";
  }
  const bool caused = s.caused.cols() > 0 && static_cast<std::size_t>(s.caused.cols()) == s.time.size();
  if (caused) out << ",caused_x_mm,caused_y_mm,caused_z_mm";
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
    if (platform) {
      for (const Eigen::Matrix3Xd* m : {&s.ee_rotation_vector, &s.ee_orientation_error})
        out << ',' << 1e3 * (*m)(0, k) << ',' << 1e3 * (*m)(1, k) << ',' << 1e3 * (*m)(2, k);
    }
    if (caused) out << ',' << 1e3 * s.caused(0, k) << ',' << 1e3 * s.caused(1, k) << ',' << 1e3 * s.caused(2, k);
    out << '\n';
  }
  return out.str();
}

void WriteSimulationFiles(const SimulationResult& result, const std::string& directory) {
  std::error_code error;
  std::filesystem::create_directories(directory, error);
  if (error) throw InputError(directory + ": cannot create the directory: " + error.message());
  // The pair (docs/simulate-command.md, "The output pair"): the series first, then the summary
  // naming it with its size and checksum, so a reader checks that both come from one run.
  const std::string series = SimulationSeriesToCsv(result.series);
  detail::WriteFileAtomically(directory + "/timeseries.csv", series);
  nlohmann::ordered_json summary = nlohmann::ordered_json::parse(SimulationSummaryToJson(result.summary));
  summary["timeseries"] = {{"file", "timeseries.csv"}, {"bytes", series.size()}, {"fnv1a64", Fnv1a64(series)}};
  detail::WriteFileAtomically(directory + "/summary.json", summary.dump(2) + "\n");
}

}  // namespace cdpm
