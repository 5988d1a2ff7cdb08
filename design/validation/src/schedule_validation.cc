// The validation's driver (docs/validate-command.md): the options, (a) the fingerprint, and
// ValidateSchedule running (b) closed_loop_scan, (c) robustness_variants, (d) simulation_check.
#include "cdpm/design/schedule_validation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

#include <nlohmann/json.hpp>

#include "cdpm/design/number_format.h"
#include "cdpm/runtime/input_error.h"
#include "closed_loop_scan.h"
#include "json/json_field.h"
#include "robustness_variants.h"
#include "simulation_check.h"
#include "validation_check.h"

namespace cdpm {

void ValidationOptions::Validate() const {
  auto fail = [](const std::string& field, double value, const std::string& rule) {
    throw InputError("validation." + field + " = " + FormatSignificant(value, 4) + ": " + rule);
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

namespace {

const char* RobotKind(const RobotDescription& robot) {
  return robot.platform ? "a rigid platform (robot version 2)" : "a point-mass EE (robot version 1)";
}

}  // namespace

void CheckSameKindOfRobot(const RobotDescription& schedule_robot, const RobotDescription& given,
                          const std::string& where) {
  if (schedule_robot.platform.has_value() == given.platform.has_value()) return;
  throw InputError(where + ": the schedule was designed for " + RobotKind(schedule_robot) + ", the given robot \"" +
                   given.name + "\" has " + RobotKind(given) + "; a schedule runs only on its own kind of robot");
}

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
    CheckSameKindOfRobot(embedded, *reference_robot, "schedule.robot");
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
  return detail::MakeCheck("fingerprint", ok ? 1.0 : 0.0, CheckRelation::kEqual, 1.0, "", detail);
}

ValidationReport ValidateSchedule(const GainSchedule& schedule, const ValidationOptions& options) {
  options.Validate();
  const auto start = std::chrono::steady_clock::now();
  ValidationReport report;
  report.context = ReadScheduleContext(schedule);
  if (options.trajectory) {
    report.context.trajectory = *options.trajectory;
    report.context.notes.push_back("trajectory: " + options.trajectory->name() + " (given)");
  }
  if (options.ik) {
    report.context.ik = *options.ik;
    report.context.notes.push_back(std::string("IK: ") + IkMethodName(*options.ik) + " (given)");
  }
  const int threads = options.threads > 0
                          ? options.threads
                          : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  auto phase = std::chrono::steady_clock::now();
  auto lap = [&phase] {
    const auto now = std::chrono::steady_clock::now();
    const double seconds = std::chrono::duration<double>(now - phase).count();
    phase = now;
    return seconds;
  };

  const detail::EvaluationPoints points = detail::SamplesAndBetween(schedule, options.points_between_samples);
  detail::CheckNominalClosedLoop(schedule, points, options.points_between_samples, threads, &report);
  report.scan_time_s = lap();
  detail::CheckRobustness(schedule, points, options, threads, &report);
  report.robustness_time_s = lap();
  if (options.simulate) detail::CheckSimulation(schedule, options, threads, &report);
  report.simulation_time_s = lap();
  report.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

}  // namespace cdpm
