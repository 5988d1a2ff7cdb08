// cdpm-design simulate: the nonlinear FE model in time with a controller (docs/simulate-command.md).
#include <algorithm>
#include <cstdio>
#include <optional>

#include "arg_parser.h"
#include "cdpm/design/fe_model.h"
#include "cdpm/design/number_format.h"
#include "cdpm/design/paper_controller.h"
#include "cdpm/design/platform_model.h"
#include "cdpm/design/simulation.h"
#include "cdpm/design/trajectory.h"
#include "cdpm/design/schedule_validation.h"
#include "cdpm/runtime/gain_schedule.h"
#include "cdpm/runtime/input_error.h"
#include "cdpm/runtime/schedule_interpolator.h"
#include "cdpm/runtime/workspace_schedule.h"
#include "command.h"
#include "enum_choices.h"
#include "json/json_field.h"
#include "option_limits.h"
#include "schedule_context_flags.h"

namespace cdpm::cli {
namespace {

void PrintSummary(const SimulationSummary& s, std::FILE* out) {
  std::fprintf(out, "simulate: %s controller, %s, %d elements/cable, %.4g s in %.3f s wall (%.1fx real time)\n",
               s.controller.c_str(), s.integrator.c_str(), s.elements_per_cable, s.duration_s,
               s.wall_time_s, s.real_time_factor);
  auto row = [&](const char* name, const Eigen::Vector3d& v, const char* unit) {
    std::fprintf(out, "  %-26s %10.4g %10.4g %10.4g  %s\n", name, v[0], v[1], v[2], unit);
  };
  std::fprintf(out, "  %-26s %10s %10s %10s\n", "", "x", "y", "z");
  row("EE error max", s.ee_error_max_mm, "mm");
  row("EE error mean", s.ee_error_mean_mm, "mm");
  row("EE error RMS", s.ee_error_rms_mm, "mm");
  row("EE velocity error max", s.ee_velocity_error_max_mm_s, "mm/s");
  if (s.platform) {
    row("orientation error max", s.ee_orientation_error_max_mrad, "mrad");
    row("orientation error RMS", s.ee_orientation_error_rms_mrad, "mrad");
  }
  std::fprintf(out, "  %-26s %10s %10s %10s\n", "", "axial", "lateral", "normal");
  row("cable-1 midpoint max |.|", s.cable1_midpoint_max_mm, "mm");
  row("cable-1 midpoint range", s.cable1_midpoint_range_mm, "mm");
  std::fprintf(out, "  min tension %.4g N, slack events %d, peak winch offset %.4g mm, rate %.4g mm/s\n",
               s.min_tension_n, s.slack_events, 1e3 * s.winch_offset_peak_m, 1e3 * s.winch_rate_peak_m_s);
  if (!s.disturbances.empty()) {
    std::fprintf(out, "  vibration caused by the disturbances (disturbed - undisturbed twin, t in [%.4g, %.4g] s):\n",
                 s.disturbance_window_start_s, s.disturbance_window_end_s);
    row("caused RMS", s.caused_rms_mm, "mm");
    row("caused peak", s.caused_peak_mm, "mm");
    row("caused settling time", s.caused_settling_time_s, "s (5 % of the peak)");
    for (int axis = 0; axis < 3; ++axis) {
      if (!s.caused_settled[axis]) std::fprintf(out, "  note: axis %c has not settled by the end\n", 'x' + axis);
    }
    if (s.twin_status != SimulationStatus::kCompleted) {
      std::fprintf(out, "  twin status: %s: %s\n", SimulationStatusName(s.twin_status), s.twin_message.c_str());
    }
  }
  if (s.status != SimulationStatus::kCompleted) {
    std::fprintf(out, "  status: %s: %s\n", SimulationStatusName(s.status), s.message.c_str());
  }
}

// Every `--disturbance SPEC` (or --disturbance=SPEC) taken out of args, parsed; the flag is
// repeatable, which ArgParser's flags are not.
std::vector<Disturbance> TakeDisturbances(std::vector<std::string>* args) {
  std::vector<Disturbance> disturbances;
  std::vector<std::string> rest;
  const std::string flag = "--disturbance";
  for (std::size_t i = 0; i < args->size(); ++i) {
    const std::string& arg = (*args)[i];
    std::string spec;
    if (arg == flag) {
      if (i + 1 >= args->size()) throw InputError("simulate: --disturbance needs a value (SPEC)");
      spec = (*args)[++i];
    } else if (arg.rfind(flag + "=", 0) == 0) {
      spec = arg.substr(flag.size() + 1);
    } else {
      rest.push_back(arg);
      continue;
    }
    try {
      disturbances.push_back(ParseDisturbance(spec));
    } catch (const InputError& e) {
      throw InputError("simulate: --disturbance " + spec + ": " + e.what());
    }
    if (static_cast<int>(disturbances.size()) > kOptionLimits.max_disturbances) {
      throw InputError("simulate: --disturbance: at most " + std::to_string(kOptionLimits.max_disturbances) +
                       " per run");
    }
  }
  *args = std::move(rest);
  return disturbances;
}

int RunSimulate(const std::vector<std::string>& given_args) {
  std::vector<std::string> args = given_args;
  const bool wants_help = std::find(args.begin(), args.end(), "--help") != args.end();
  const std::vector<Disturbance> disturbances = wants_help ? std::vector<Disturbance>{} : TakeDisturbances(&args);
  ArgParser parser(
      "simulate",
      "Simulates the nonlinear FE model of the robot along a trajectory with a vibration\n"
      "controller (none, the seed's `paper` length feedback, or a gain schedule) and writes\n"
      "DIR/timeseries.csv and DIR/summary.json (docs/simulate-command.md).");
  parser.AddOption("robot", "FILE", "robot file; default: the schedule's robot, else the paper case");
  parser.AddOption("trajectory", "FILE",
                   "trajectory file; default: the schedule's design.trajectory, else the paper circle\n"
                   "(refused when it contradicts the schedule's)");
  parser.AddOption("controller", "KIND", "none | paper | schedule", "none");
  parser.AddOption("schedule", "FILE",
                   "gain schedule (schedule controller; for paper: a length schedule, default: "
                   "designed now by the length synthesis)");
  parser.AddOption("ik", "METHOD",
                   "nominal lengths for none and paper: " + kIkChoices.List() +
                       "; default: the schedule's design.ik, else " + IkMethodName(IkMethod::kSag));
  parser.AddOption("duration", "S", "simulated time [s]; default: the trajectory's duration");
  parser.AddOption("start", "STATE", "rest (static equilibrium at the start) | moving", "rest");
  parser.AddOption("integrator", "NAME", "generalized-alpha | rk4", "generalized-alpha");
  parser.AddOption("rho-inf", "R", "generalised-alpha spectral radius at infinity, [0, 1]", "0.5");
  parser.AddOption("control-rate", "HZ", "controller rate, zero-order hold [Hz]", "1000");
  parser.AddOption("steps-per-period", "K", "implicit steps per control period", "1");
  parser.AddOption("winch-lag", "S", "winch lag tau [s]; default: the schedule's");
  parser.AddOption("elements", "N", "elements per cable (overrides the robot's)");
  parser.AddOption("beta", "B", "Rayleigh beta [s] of the simulated robot (overrides the robot's)");
  parser.AddOption("paper-samples", "K", "samples of the paper controller's schedule", "40");
  parser.AddOption("paper-gain", "G",
                   "paper controller with a hand-set decentralised gain K_T = G I [m/N] instead of "
                   "the length synthesis");
  parser.AddOption("output-interval", "S", "time-series spacing [s]; default: every control period");
  parser.AddOption("disturbance", "SPEC",
                   "repeatable: impulse:J,axis,t0[,duration] | payload:dm,t0 | gust:rms,fc,seed\n"
                   "(docs/simulate-command.md, Disturbances); also runs the undisturbed twin");
  parser.AddOption("schedule-at", "S",
                   "with a `hold` trajectory and a schedule: the schedule's gains at s = S, frozen "
                   "(default: its first sample)");
  parser.AddOption("out", "DIR", "output directory (created)");
  parser.AddFlag("json", "print the summary JSON on stdout");
  if (!parser.Parse(args)) return 0;

  const OptionLimits& lim = kOptionLimits;
  const std::string out_dir = parser.String("out");
  CheckOutputDirectory(out_dir, "out");
  const std::string kind = parser.Choice("controller", {"none", "paper", "schedule"});
  SimulationOptions options;
  if (parser.Has("ik")) kIkChoices.Parse(parser, "ik");  // a bad name before any file is read
  options.start = parser.Choice("start", {"rest", "moving"}) == "rest" ? StartState::kRest : StartState::kMoving;
  options.integrator = parser.Choice("integrator", {"generalized-alpha", "rk4"}) == "rk4"
                           ? IntegratorKind::kRk4
                           : IntegratorKind::kGeneralizedAlpha;
  options.rho_inf = parser.Number("rho-inf", 0.0, 1.0);
  options.control_rate = parser.Number("control-rate", lim.min_control_rate, lim.max_control_rate, "Hz");
  options.steps_per_control_period = parser.Integer("steps-per-period", 1, lim.max_steps_per_period);
  if (parser.Has("duration")) options.duration = parser.Number("duration", 0.0, lim.max_duration, "s");
  if (parser.Has("winch-lag")) options.winch_lag = parser.Number("winch-lag", 0.0, lim.max_winch_lag, "s");
  if (parser.Has("output-interval")) options.output_interval = parser.Number("output-interval", 0.0, lim.max_duration, "s");
  ValidateNamingFlags("simulate", [&] { options.Validate(); },
                      {{"simulation.duration", "duration"}, {"simulation.control_rate", "control-rate"},
                       {"simulation.steps_per_control_period", "steps-per-period"},
                       {"simulation.rho_inf", "rho-inf"}, {"simulation.winch_lag", "winch-lag"},
                       {"simulation.output_interval", "output-interval"}});

  // A time schedule, or a workspace schedule (docs/schedule-format.md, "Workspace schedules")
  // evaluated at the trajectory's commanded position and acceleration.
  std::optional<GainSchedule> schedule;
  std::optional<WorkspaceSchedule> workspace;
  if (parser.Has("schedule")) {
    const std::string path = parser.String("schedule");
    if (IsWorkspaceScheduleText(detail::ReadTextFile(path))) {
      workspace = LoadWorkspaceSchedule(path);
    } else {
      schedule = LoadGainSchedule(path);
    }
  }
  if (workspace && kind == "paper") {
    throw InputError("simulate: --controller paper needs a length time schedule; " + parser.String("schedule") +
                     " is a workspace schedule (use --controller schedule)");
  }
  if (kind == "schedule" && !schedule && !workspace) throw InputError("simulate: --controller schedule needs --schedule FILE");
  if (kind == "none") schedule.reset();

  RobotDescription robot = parser.Has("robot") ? LoadRobotFile(parser.String("robot"))
                           : schedule          ? schedule->data().robot
                           : workspace         ? workspace->data().robot
                                               : PaperRobot();
  if (parser.Has("elements")) robot.elements_per_cable = parser.Integer("elements", 1, lim.max_elements);
  if (parser.Has("beta")) robot.rayleigh_beta = parser.Number("beta", 0.0, lim.max_beta, "s");
  const std::string* schedule_fingerprint = schedule ? &schedule->fingerprint() : workspace ? &workspace->fingerprint() : nullptr;
  if (schedule_fingerprint && RobotFingerprint(robot) != *schedule_fingerprint) {
    std::fprintf(stderr, "simulate: note: the simulated robot differs from the schedule's (fingerprint %s, schedule %s)\n",
                 RobotFingerprint(robot).c_str(), schedule_fingerprint->c_str());
  }
  // The trajectory and IK: the flags, else the schedule's design record, else the paper circle
  // and sag (noted). A `hold` with a schedule is not the schedule's trajectory: the EE is held
  // where the schedule has no samples, so the controller is the schedule's gains at one s, frozen,
  // about the nominal configuration of the hold point (docs/simulate-command.md, "Holding").
  std::optional<Trajectory> held;
  if (parser.Has("trajectory") && schedule) {
    Trajectory given = LoadTrajectoryFile(parser.String("trajectory"));
    if (given.type() == "hold") held = given;
  }
  if (parser.Has("schedule-at") && !held) {
    throw InputError("simulate: --schedule-at needs a `hold` --trajectory and a --schedule");
  }
  RunContext context;
  if (held) {
    context.trajectory = *held;
    if (schedule->data().design) {
      const ScheduleContext recorded = ReadScheduleContext(*schedule);
      context.ik = recorded.ik;
      context.assumed_alpha = recorded.structural_alpha;
      context.assumed_beta = recorded.structural_beta;
    }
    if (parser.Has("ik")) context.ik = kIkChoices.Parse(parser, "ik");
  } else {
    context = ContextFromSchedule(parser, schedule ? &*schedule : nullptr);
    // A workspace schedule records no trajectory: --trajectory, else the paper circle (noted);
    // its design IK for the nominal lengths of `none`.
    if (workspace && workspace->data().design && !parser.Has("ik")) {
      IkMethodFromName(workspace->data().design->ik, &context.ik);
    }
  }
  for (const auto& note : context.notes) std::fprintf(stderr, "simulate: note: %s\n", note.c_str());
  if (context.assumed_beta && !parser.Has("beta") &&
      (*context.assumed_alpha != robot.rayleigh_alpha || *context.assumed_beta != robot.rayleigh_beta)) {
    std::fprintf(stderr,
                 "simulate: note: simulating the robot's own damping (alpha = %.4g 1/s, beta = %.4g s); the "
                 "design assumed alpha = %.4g 1/s, beta = %.4g s (provenance.structural_damping; --beta to "
                 "simulate with it)\n",
                 robot.rayleigh_alpha, robot.rayleigh_beta, *context.assumed_alpha, *context.assumed_beta);
  }
  const Trajectory& trajectory = context.trajectory;
  options.ik = context.ik;
  // Bounded work and memory: the number of steps and of time-series rows.
  const double duration = options.duration > 0.0 ? options.duration : trajectory.duration();
  const double steps = duration * options.control_rate * options.steps_per_control_period;
  if (steps > lim.max_simulated_steps) {
    throw InputError("simulate: " + std::to_string(static_cast<long long>(steps)) +
                     " integration steps (duration x --control-rate x --steps-per-period), more "
                     "than the limit of 10000000; shorten --duration or lower the rate");
  }
  const double row_interval = std::max(options.output_interval, 1.0 / options.control_rate);
  if (duration / row_interval > lim.max_output_rows) {
    throw InputError("simulate: " + std::to_string(static_cast<long long>(duration / row_interval)) +
                     " time-series rows, more than the limit of 1000000; raise --output-interval");
  }
  if (robot.platform && kind == "paper") {
    throw InputError("simulate: --controller paper is for point-mass robots; " + robot.name +
                     " has a rigid platform (use none, or schedule with a time schedule)");
  }
  if (robot.platform && workspace) {
    throw InputError("simulate: a workspace schedule is for point-mass robots; " + robot.name +
                     " has a rigid platform (use a time schedule)");
  }
  if (kind == "paper" && !schedule) {
    const int samples = parser.Integer("paper-samples", 2, lim.max_samples);
    if (parser.Has("paper-gain")) {
      const int n = robot.num_cables();
      schedule = ConstantGainSchedule(robot, trajectory, options.ik, ActuatorKind::kLength, 0.0,
                                      parser.Number("paper-gain", -lim.max_paper_gain, lim.max_paper_gain, "m/N") * Eigen::MatrixXd::Identity(n, n),
                                      Eigen::VectorXd::Zero(n), samples);
    } else {
      std::fprintf(stderr, "simulate: designing the paper controller (length synthesis, %s IK)...\n",
                   IkMethodName(options.ik));
      schedule = DesignPaperController(robot, trajectory, options.ik, samples);
    }
  }

  if (held && schedule && kind != "none") {
    const double s_at = parser.Has("schedule-at")
                            ? parser.Number("schedule-at", -lim.max_scheduling_value, lim.max_scheduling_value, "s")
                            : schedule->s_min();
    ScheduleWorkspace workspace(*schedule);
    ScheduleEvaluation at(*schedule);
    Evaluate(*schedule, s_at, &workspace, &at);
    const Eigen::Vector3d p = held->Evaluate(0.0).position;
    std::fprintf(stderr,
                 "simulate: note: holding the EE at (%.4g, %.4g, %.4g) m with the schedule's gains at s = %.4g%s, "
                 "frozen, about the %s IK's nominal configuration there\n",
                 p.x(), p.y(), p.z(), at.s_used, at.clamped ? " (clamped into its range)" : "", IkMethodName(options.ik));
    schedule = ConstantGainSchedule(robot, trajectory, options.ik, schedule->actuator(), schedule->data().winch_lag,
                                    at.K_T, at.K_L, 2);
  }

  // A payload may not leave the EE without mass (the simulation checks it too; here the flag is named).
  double mass_change = 0.0;
  for (const Disturbance& d : disturbances) {
    if (d.kind != DisturbanceKind::kPayload) continue;
    mass_change += std::min(d.mass_change, 0.0);
    if (!(robot.ee_mass + mass_change > 0.0)) {
      throw InputError("simulate: --disturbance " + d.spec + ": dm: the EE mass " + FormatSignificant(robot.ee_mass, 6) +
                       " kg must stay > 0");
    }
  }
  options.disturbances = disturbances;
  SimulationController controller;
  controller.kind = kind == "none" ? ControllerKind::kNone
                    : kind == "paper" ? ControllerKind::kPaper
                                      : ControllerKind::kSchedule;
  controller.schedule = schedule ? &*schedule : nullptr;
  if (kind == "schedule" && workspace) controller.workspace = &*workspace;
  // A rigid platform (robot file version 2): the Newton–Euler simulation (docs/simulate-command.md,
  // "Rigid platforms"); otherwise the point mass's FE model.
  const SimulationResult result = robot.platform
                                      ? Simulate(PlatformModel(robot), trajectory, controller, options)
                                      : Simulate(FeModel(robot), trajectory, controller, options);

  WriteSimulationFiles(result, out_dir);
  const std::string summary_json = SimulationSummaryToJson(result.summary);
  if (parser.Flag("json")) {
    std::fputs(summary_json.c_str(), stdout);
    PrintSummary(result.summary, stderr);
  } else {
    PrintSummary(result.summary, stdout);
    std::printf("  wrote %s/timeseries.csv and %s/summary.json\n", out_dir.c_str(), out_dir.c_str());
  }
  if (result.status != SimulationStatus::kCompleted) {
    std::fprintf(stderr, "simulate: %s\n", result.message.c_str());
    return 3;
  }
  return 0;
}

const Registration kSimulate{{"simulate", "simulate the nonlinear model along a trajectory", &RunSimulate}};

}  // namespace
}  // namespace cdpm::cli
