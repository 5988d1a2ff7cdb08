// cdpm-design limits: what winch control can reach, per mode (docs/limits-command.md).
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "arg_parser.h"
#include "cdpm/design/scheduled_gains.h"
#include "cdpm/design/fe_model.h"
#include "cdpm/design/lqr_reference.h"
#include "cdpm/design/mode_limits.h"
#include "cdpm/design/nominal_model.h"
#include "cdpm/design/schedule_synthesis.h"
#include "cdpm/design/schedule_validation.h"
#include "cdpm/design/trajectory_target.h"
#include "cdpm/runtime/gain_schedule.h"
#include "cdpm/runtime/input_error.h"
#include "cdpm/runtime/robot_description.h"
#include "cdpm/runtime/schedule_interpolator.h"
#include "command.h"
#include "enum_choices.h"
#include "option_limits.h"
#include "schedule_context_flags.h"

namespace cdpm::cli {
namespace {

int RunLimits(const std::vector<std::string>& args) {
  ArgParser parser("limits",
                   "What winch control can reach, per mode: for every undamped mode below a frequency\n"
                   "cap, its frequency f and EE participation pi, its open-loop damping, its damping with\n"
                   "the schedule's gains at s, the best damping a full-state LQR of the same winches\n"
                   "reaches when aimed at that mode alone (effort swept), and controllability and\n"
                   "observability indices; then the full-state LQR reference of the vibration goal.");
  parser.AddOption("schedule", "FILE", "a gain schedule: robot, context and gains at --s from it");
  parser.AddOption("s", "S", "scheduling value [s] (with --schedule)", "0");
  parser.AddOption("trajectory", "FILE", "with --schedule: the trajectory (default the schedule's design.trajectory)");
  parser.AddOption("robot", "FILE", "without --schedule: the robot file; default the paper case");
  parser.AddOption("at", "X,Y,Z", "without --schedule: the EE position [m] (at rest)", "1,0,0");
  parser.AddOption("ik", "METHOD", kIkChoices.List() + "; default: the schedule's design.ik, else sag");
  parser.AddOption("beta", "S", "structural damping beta [s]; default: the schedule's assumed one, else the\n"
                                "robot's, else 1e-5 (the design's assumption)");
  parser.AddOption("max-frequency", "HZ", "modes below this frequency [Hz]", "10");
  parser.AddOption("max-effort", "U", "LQR sweep: largest peak winch rate after a 10 mm modal release [m/s]", "1");
  parser.AddFlag("json", "print one JSON object instead of the table");
  if (!parser.Parse(args)) return 0;

  ModeLimitsOptions options;
  options.max_frequency_hz = parser.Number("max-frequency", 1e-3, 1e4, "Hz");
  options.max_effort = parser.Number("max-effort", 1e-9, 1e6, "m/s");
  std::optional<double> beta;
  if (parser.Has("beta")) beta = parser.Number("beta", 0.0, kOptionLimits.max_beta, "s");
  if (parser.Has("schedule") && (parser.Has("robot"))) {
    throw InputError("limits: --robot is for a point without a schedule; the schedule carries its robot");
  }

  RobotDescription robot;
  ActuatorModel actuator;
  NominalTarget target;  // the EE's (a platform's: at its nominal orientation without a schedule)
  IkMethod ik = IkMethod::kSag;
  StructuralDamping damping;
  std::optional<Gains> gains;
  std::vector<std::string> notes;
  double s = 0.0;
  std::string where;
  if (parser.Has("schedule")) {
    const std::string path = parser.String("schedule");
    const std::string text = ReadScheduleFile(path);
    const ValidationCheck fingerprint = CheckScheduleFingerprint(text, nullptr);
    if (!fingerprint.passed) throw InputError("limits: " + path + ": " + fingerprint.detail);
    const GainSchedule schedule = ParseGainSchedule(text, path);
    const ScheduleData& data = schedule.data();
    const RunContext context = ContextFromSchedule(parser, &schedule);
    notes = context.notes;
    const ScheduleContext recorded = ReadScheduleContext(schedule);
    robot = data.robot;
    actuator = ActuatorModel{data.actuator, data.winch_lag};
    ik = context.ik;
    damping = {recorded.structural_alpha, recorded.structural_beta};
    options.participation_min = recorded.targets.participation_min;
    s = parser.Number("s", -kOptionLimits.max_scheduling_value, kOptionLimits.max_scheduling_value, "s");
    ScheduleWorkspace workspace(schedule);
    ScheduleEvaluation evaluation(schedule);
    Evaluate(schedule, s, &workspace, &evaluation);
    if (evaluation.clamped) {
      throw InputError("limits: --s " + parser.String("s") + " is outside the schedule's range");
    }
    target = TrajectoryTarget(context.trajectory, evaluation.s_used, robot);
    gains = GainsOf(evaluation);
    char buffer[160];
    std::snprintf(buffer, sizeof(buffer), "schedule %s at s = %.6g s: EE at (%.4g, %.4g, %.4g) m", path.c_str(), s,
                  target.position.x(), target.position.y(), target.position.z());
    where = buffer;
  } else {
    robot = parser.Has("robot") ? LoadRobotFile(parser.String("robot")) : PaperRobot();
    target.position = parser.Numbers("at", 3, kOptionLimits.max_position);
    if (robot.platform) target.rotation = RotationFromVector(robot.platform->orientation);
    if (parser.Has("ik")) ik = kIkChoices.Parse(parser, "ik");
    damping = RobotDamping(robot);
    if (damping.alpha == 0.0 && damping.beta == 0.0) {
      damping.beta = kAssumedStructuralBeta;
      notes.push_back("structural damping: the robot has none; assuming beta = 1e-5 s as the design does");
    }
    char buffer[160];
    std::snprintf(buffer, sizeof(buffer), "robot %s at (%.4g, %.4g, %.4g) m, at rest (no schedule)",
                  robot.name.c_str(), target.position.x(), target.position.y(), target.position.z());
    where = buffer;
  }
  if (beta) {
    damping.beta = *beta;
    notes.push_back("structural damping: beta from --beta");
  }
  const NominalModel model(robot);
  const NominalPoint nominal = model.Compute(target, ik, damping, "limits: " + where);
  const Gains* scheduled = gains ? &*gains : nullptr;
  const ModeLimitsReport report =
      model.is_platform() ? AnalyzePlatformModeLimits(nominal.linear, actuator, scheduled, options)
                          : AnalyzeModeLimits(model.point_mass(), nominal.equilibrium, nominal.linear, actuator,
                                              scheduled, options);
  const VibrationLqrReference& vib = report.vibration;

  if (parser.Flag("json")) {
    nlohmann::json out = nlohmann::json::parse(ModeLimitsJson(report));
    out["where"] = where;
    out["structural_damping"] = {{"alpha", damping.alpha}, {"beta", damping.beta}};
    out["context_notes"] = notes;
    const VibrationLqrOptions vo;
    auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
    out["vibration_lqr"] = {{"status", LqrStatusName(vib.lqr.status)},
                            {"message", vib.lqr.message},
                            {"ee_displacement_ref_m", vo.ee_displacement_ref},
                            {"winch_offset_ref_m", vo.winch_offset_ref},
                            {"command_ref", vo.command_ref},
                            {"relative_residual", num(vib.lqr.relative_residual)},
                            {"closed_loop_abscissa", num(vib.lqr.closed_loop_abscissa)},
                            {"impulse_cost", {num(vib.impulse_cost[0]), num(vib.impulse_cost[1]), num(vib.impulse_cost[2])}},
                            {"h2_cost", num(vib.h2_cost)}};
    std::printf("%s\n", out.dump(2).c_str());
    return 0;
  }
  std::printf("%s\n", where.c_str());
  for (const auto& note : notes) std::printf("  %s\n", note.c_str());
  std::printf("  structural damping: alpha = %.4g 1/s, beta = %.4g s; actuator %s\n", damping.alpha, damping.beta,
              actuator.kind == ActuatorKind::kRate ? "rate" : "length");
  std::printf("  LQR per mode: effort weight r swept over 1e%g..1e%g; effort = peak winch command after a "
              "%.0f mm modal release, <= %g\n\n", options.decade_min, options.decade_max,
              1e3 * options.reference_amplitude, options.max_effort);
  std::fputs(ModeLimitsTable(report).c_str(), stdout);
  for (const auto& note : report.notes) std::printf("note: %s\n", note.c_str());
  std::printf("\nvibration LQR reference (EE displacement / 1 mm, winch offsets / 10 mm, command / 0.1): %s",
              LqrStatusName(vib.lqr.status));
  if (vib.lqr.solved()) {
    std::printf(", H2 cost of unit EE impulses x %.4g, y %.4g, z %.4g (total %.4g), closed-loop abscissa %.3g 1/s\n",
                vib.impulse_cost[0], vib.impulse_cost[1], vib.impulse_cost[2], vib.h2_cost,
                vib.lqr.closed_loop_abscissa);
  } else {
    std::printf(" (%s)\n", vib.lqr.message.c_str());
  }
  return 0;
}

const Registration kLimits{{"limits", "per mode: damping open loop, with the schedule, and the full-state LQR bound",
                            &RunLimits}};

}  // namespace
}  // namespace cdpm::cli
