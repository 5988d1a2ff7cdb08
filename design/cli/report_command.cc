// cdpm-design report: the seed's study end to end on the embedded default, side by side with
// ours, as a self-contained HTML page (docs/report-command.md).
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <optional>

#include "arg_parser.h"
#include "cdpm/design/fe_model.h"
#include "cdpm/design/inverse_kinematics.h"
#include "cdpm/design/number_format.h"
#include "cdpm/design/parallel_for.h"
#include "cdpm/design/schedule_synthesis.h"
#include "cdpm/design/schedule_validation.h"
#include "cdpm/design/paper_controller.h"
#include "cdpm/design/scenario_study.h"
#include "cdpm/design/simulation.h"
#include "cdpm/design/study_report.h"
#include "cdpm/design/trajectory.h"
#include "cdpm/runtime/gain_schedule.h"
#include "cdpm/runtime/input_error.h"
#include "cdpm/runtime/schedule_interpolator.h"
#include "command.h"
#include "default_goal.h"
#include "option_limits.h"
#include "schedule_context_flags.h"

namespace cdpm::cli {
namespace {

using Clock = std::chrono::steady_clock;

double Since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Runs a and b at the same time (the machine has two cores); a's exception first.
void InParallel(const std::function<void()>& a, const std::function<void()>& b) {
  detail::ParallelFor(2, 2, [&](int lane) { lane == 0 ? a() : b(); });
}

// Nominal lengths and EE-end tensions along the trajectory (the seed's Figs 7–8), `count` points.
void NominalAlong(const FeModel& model, const Trajectory& trajectory, IkMethod ik, int count,
                  std::vector<double>* time, Eigen::MatrixXd* lengths, Eigen::MatrixXd* tensions) {
  const int N = model.num_cables();
  time->resize(count);
  lengths->resize(N, count);
  tensions->resize(N, count);
  Equilibrium previous;
  for (int k = 0; k < count; ++k) {
    const double t = trajectory.duration() * k / (count - 1);
    const TrajectoryPoint p = trajectory.Evaluate(t);
    previous = SolveInverseKinematics(model, p.position, p.acceleration, ik, k > 0 ? &previous : nullptr);
    (*time)[k] = t;
    lengths->col(k) = previous.L;
    tensions->col(k) = previous.tension_ee_end;
  }
}

// A goal's column of the scenarios: the stored schedule `path` of --`flag` ("none": no column), if it
// is this robot's, designed along this circle and by `goal`; else none, and `note` says why.
std::optional<GainSchedule> LoadGoalSchedule(const std::string& path, const std::string& flag, SynthesisGoal goal,
                                             const RobotDescription& robot, const Trajectory& trajectory,
                                             std::string* note) {
  const std::string name = SynthesisGoalName(goal);
  if (path == "none") return std::nullopt;
  if (!std::filesystem::exists(path)) {
    *note = "No " + name + " column: " + path + " does not exist.";
    return std::nullopt;
  }
  const std::string text = ReadScheduleFile(path);
  const ValidationCheck fingerprint = CheckScheduleFingerprint(text, &robot);
  if (!fingerprint.passed) {
    *note = "No " + name + " column: " + path + " does not match the embedded robot (" + fingerprint.detail + ").";
    return std::nullopt;
  }
  GainSchedule schedule = ParseGainSchedule(text, path);
  if (schedule.data().provenance.goal != name || !schedule.data().design ||
      ReadScheduleContext(schedule).trajectory.ToJson() != trajectory.ToJson()) {
    throw InputError("report: --" + flag + " " + path + ": expected a " + name +
                     " schedule designed along the paper circle (provenance.goal " + schedule.data().provenance.goal +
                     ")");
  }
  *note = "The " + name + " column: " + path + " (along the circle; held at the centre, its gains at s = " +
          FormatSignificant(schedule.s_min(), 3) + " s frozen).";
  return schedule;
}

// The column's label: "min-vibration schedule (rate), the default design" for synthesize's default goal.
std::string GoalLabel(SynthesisGoal goal, const GainSchedule& schedule) {
  return std::string(SynthesisGoalName(goal)) + " schedule (" + ActuatorKindName(schedule.actuator()) + ")" +
         (goal == kDefaultTrajectoryGoal ? ", the default design" : "");
}

int RunReport(const std::vector<std::string>& args) {
  ArgParser parser(
      "report",
      "Runs the seed's study on the embedded default (paper robot, circle): nominal lengths and\n"
      "tensions, simulations without control, with the seed's controller and with our schedule,\n"
      "the damping along the trajectory and the validation, and writes DIR/index.html (self-\n"
      "contained, inline SVG) and DIR/summary.json. Our schedule is schedules/paper-circle.json (the\n"
      "default design, goal min-vibration) when its fingerprint matches the embedded robot, else it is\n"
      "synthesized with the library's defaults. The scenario tables have a column for each goal's stored schedule.");
  parser.AddOption("out", "DIR", "output directory");
  parser.AddOption("schedule", "FILE", "our schedule",
                   std::string(CDPM_SOURCE_DIR) + "/schedules/paper-circle.json");
  parser.AddOption("duration", "S", "simulated time of every run [s]; 0: one period", "0");
  parser.AddOption("paper-gain", "G",
                   "the seed's controller: hand-set decentralised length feedback K_T = G I [m/N]", "-1e-5");
  const std::string stored = std::string(CDPM_SOURCE_DIR) + "/schedules/";
  parser.AddOption("examples", "FILES",
                   "comma-separated schedules of example robots, a section each (validated as `validate` "
                   "does, with --duration); none: no such section",
                   stored + "three-cable.json," + stored + "redundant-eight.json," + stored + "long-span.json," + stored +
                       "cogiro.json," + stored + "fast-cabin.json");
  parser.AddFlag("paper-synthesis",
                 "design the seed's controller by the `length` synthesis first (the hand-set gain if it fails)");
  parser.AddOption("scenario-duration", "S",
                   "scenarios: cap every scenario run's window at S [s]; 0: the full durations (hammer and payload\n"
                   "10 s, gust 60 s, smooth start its trajectory's 13 s)", "0");
  parser.AddOption("max-damping-schedule", "FILE",
                   "the max-damping schedule of the scenario tables' max-damping column (none: no column)",
                   std::string(CDPM_SOURCE_DIR) + "/schedules/paper-circle-max-damping.json");
  parser.AddOption("min-vibration-schedule", "FILE",
                   "the min-vibration schedule of the scenario tables' min-vibration column (none: no column)",
                   std::string(CDPM_SOURCE_DIR) + "/schedules/paper-circle.json");
  parser.AddOption("smooth-start-samples", "K",
                   "samples of our schedule designed along the smooth-start circle", "40");
  if (!parser.Parse(args)) return 0;
  const std::string out = parser.String("out");
  const double scenario_duration =
      parser.Number("scenario-duration", 0.0, kOptionLimits.max_duration, "s");
  const int smooth_samples = parser.Integer("smooth-start-samples", 2, kOptionLimits.max_samples);
  const double duration = parser.Number("duration", 0.0, kOptionLimits.max_duration, "s");
  CheckOutputDirectory(out, "out");
  const auto start = Clock::now();

  const RobotDescription robot = PaperRobot();
  const Trajectory trajectory = PaperCircle();
  const FeModel model(robot);
  StudyInputs in;
  in.robot = robot;
  in.trajectory_description =
      "the seed's horizontal circle p(t) = (R cos wt, R sin wt, 0), R = 1 m, T = 10 s, centred "
      "(0, 0, 0), 10 m below the anchors' plane";

  // Our schedule: the stored one if it is this robot's, else synthesized now.
  const std::string schedule_path = parser.String("schedule");
  std::optional<GainSchedule> ours;
  if (std::filesystem::exists(schedule_path)) {
    const std::string text = ReadScheduleFile(schedule_path);
    const ValidationCheck fingerprint = CheckScheduleFingerprint(text, &robot);
    if (fingerprint.passed) {
      ours = ParseGainSchedule(text, schedule_path);
      in.schedule_source = schedule_path + " (its fingerprint matches the embedded paper robot: " +
                           fingerprint.detail + ")";
    } else {
      in.schedule_source = "synthesized now with the defaults, because " + schedule_path +
                           " does not match the embedded robot (" + fingerprint.detail + ")";
    }
  } else {
    in.schedule_source = "synthesized now with the defaults (" + schedule_path + " does not exist)";
  }
  std::fprintf(stderr, "report: our schedule: %s\n", in.schedule_source.c_str());
  // Its context (the validation's reader, whose notes the page shows): the study is the circle,
  // so a schedule whose design record names another trajectory is refused.
  if (ours && ours->data().design) {
    const ScheduleContext context = ReadScheduleContext(*ours);
    if (context.trajectory.ToJson() != trajectory.ToJson()) {
      throw InputError("report: --schedule " + schedule_path + " was designed along its design.trajectory (" +
                       DescribeTrajectory(context.trajectory) + "), which contradicts the report's trajectory (" +
                       DescribeTrajectory(trajectory) + "); give a schedule designed along the paper circle");
    }
  }

  // Two lanes at once (the machine has two cores):
  //  seed's: its controller (simulation.h: the `length` synthesis along the circle on the seed's
  //          massless IK), the nominal configuration on the massless IK, the runs without control
  //          and with its controller;
  //  ours:   our schedule (synthesized if needed), the nominal configuration on the sag IK, and the
  //          validation (its closed-loop scan and its two simulations, with and without control).
  std::optional<GainSchedule> paper;
  std::string paper_error, paper_source;
  const double paper_gain =
      parser.Number("paper-gain", -kOptionLimits.max_paper_gain, kOptionLimits.max_paper_gain, "m/N");
  SimulationResult uncontrolled_seed, paper_run;
  ScheduleScan paper_scan;
  double seed_lane = 0.0, ours_lane = 0.0;
  ValidationReport report;
  std::vector<std::string> our_failures;
  // The smooth start (docs/trajectory-format.md, ramp_time): our stored schedule is designed
  // along the plain circle (s = t at its positions), so it cannot drive the ramped one; a schedule
  // is designed along the ramped circle here, with the library's defaults (max-damping).
  const Trajectory smooth_start = Trajectory::RampedCircle(Eigen::Vector3d::Zero(), 1.0, 10.0, 0.0, 3.0,
                                                           "smooth-start circle, ramp 3 s");
  std::optional<GainSchedule> ours_smooth;
  std::string smooth_note;
  double smooth_time = 0.0;
  InParallel(
      [&] {
        const auto lane = Clock::now();
        try {
          DesignOptions options;
          options.threads = 1;
          options.samples = smooth_samples;
          ScheduleDesign design = DesignSchedule(robot, smooth_start, options);
          for (const auto& f : design.failures) smooth_note += (smooth_note.empty() ? "" : "; ") + f;
          if (design.failures.empty()) ours_smooth = GainSchedule::FromData(std::move(design.schedule));
        } catch (const InputError& e) {
          smooth_note = e.what();
        }
        smooth_time = Since(lane);
        if (parser.Flag("paper-synthesis")) {
          try {
            paper = DesignPaperController(robot, trajectory, IkMethod::kMassless);
            paper_source = "a length-actuator schedule from this project's `length` synthesis along the "
                           "circle (massless IK)";
          } catch (const InputError& e) {
            paper_error = e.what();
          }
        }
        if (!paper) {
          const int n = robot.num_cables();
          paper = ConstantGainSchedule(robot, trajectory, IkMethod::kMassless, ActuatorKind::kLength, 0.0,
                                       paper_gain * Eigen::MatrixXd::Identity(n, n), Eigen::VectorXd::Zero(n));
          paper_source = "the seed's decentralised static tension feedback with a hand-set gain, "
                         "dL = -G dT on every cable, G = " + FormatSignificant(paper_gain, 6) +
                         " m/N (negative G stiffens the cables: the seed's 'amplitude decreases, frequency "
                         "increases'; docs/simulate-command.md), nominal lengths from the massless IK";
        }
        std::vector<double> time_massless;
        NominalAlong(model, trajectory, IkMethod::kMassless, 201, &time_massless,
                     &in.lengths_massless, &in.tensions_massless);
        SimulationOptions seed_setup;
        seed_setup.duration = duration;
        seed_setup.ik = IkMethod::kMassless;
        uncontrolled_seed = Simulate(model, trajectory, {ControllerKind::kNone, nullptr}, seed_setup);
        paper_run = Simulate(model, trajectory, {ControllerKind::kPaper, &*paper}, seed_setup);
        // Its closed loop along s, as the validation computes it (the robot's own damping).
        ValidationOptions scan_only;
        scan_only.robustness = false;
        scan_only.simulate = false;
        scan_only.threads = 1;
        paper_scan = ValidateSchedule(*paper, scan_only).scan;
        seed_lane = Since(lane);
      },
      [&] {
        const auto lane = Clock::now();
        if (!ours) {
          DesignOptions options;
          options.threads = 1;
          ScheduleDesign design = DesignSchedule(robot, trajectory, options);
          our_failures = design.failures;
          ours = GainSchedule::FromData(std::move(design.schedule));
        }
        NominalAlong(model, trajectory, IkMethod::kSag, 201, &in.nominal_time, &in.lengths_sag,
                     &in.tensions_sag);
        ValidationOptions validation;
        validation.simulation_duration = duration;
        validation.threads = 0;  // both cores: the seed's lane is short
        report = ValidateSchedule(*ours, validation);
        ours_lane = Since(lane);
      });
  in.timings_s.push_back({"seed's lane: the smooth-start schedule, its controller, nominal (massless IK), 2 runs", seed_lane});
  in.timings_s.push_back({"our lane: schedule loaded or synthesized, nominal (sag IK), validation with 2 runs",
                          ours_lane});

  // The example robots beyond the seed, one after the other (each validation uses both cores).
  const auto examples_start = Clock::now();
  const std::string examples = parser.String("examples");
  for (std::size_t begin = 0; examples != "none" && begin < examples.size();) {
    std::size_t end = examples.find(',', begin);
    if (end == std::string::npos) end = examples.size();
    const std::string path = examples.substr(begin, end - begin);
    begin = end + 1;
    if (path.empty()) continue;
    std::fprintf(stderr, "report: example robot schedule %s\n", path.c_str());
    ValidationOptions validation;
    validation.simulation_duration = duration;
    validation.threads = 0;
    // A rigid platform's robustness variants cost minutes (222 dof, 5 variants): `validate` runs them.
    ValidationOptions platform = validation;
    platform.robustness = false;
    in.robots.push_back(StudyStoredSchedule(path, validation, platform));
  }
  if (!in.robots.empty()) in.timings_s.push_back({"example robots: validation", Since(examples_start)});
  for (const auto& f : our_failures) in.notes.push_back("Our synthesis reported: " + f);
  in.validation = report.checks;
  in.ours_scan = report.scan;
  in.damping_target = report.context.targets.min_ee_damping;
  for (const auto& note : report.context.notes) in.notes.push_back("Validation context: " + note + ".");
  in.notes.push_back("The seed's controller here is " + paper_source +
                     "; the seed's own gains are not published.");
  if (!paper_error.empty()) {
    const std::string shown = paper_error.size() > 400 ? paper_error.substr(0, 400) + " ..." : paper_error;
    in.notes.push_back("The length synthesis was tried first and failed (model.md §5: on the undamped "
                       "robot this law cannot add damping): " + shown);
  }
  in.paper_damping_s = paper_scan.s;
  in.paper_damping = paper_scan.min_ee_damping;
  in.uncontrolled_seed = {"no control (massless IK)", "#999999", true, std::move(uncontrolled_seed)};
  in.paper = {"seed's controller (length, massless IK)", "#D55E00", false, std::move(paper_run)};
  in.uncontrolled_ours = {std::string("no control (") + IkMethodName(report.context.ik) + " IK)", "#000000", false,
                          std::move(report.uncontrolled)};
  in.ours = {"our schedule (" + ours->data().provenance.goal + ", " + ActuatorKindName(ours->data().actuator) + ", " +
                 IkMethodName(report.context.ik) + " IK)",
             "#0072B2", false, std::move(report.scheduled)};

  // The scenarios (scenario_study.h): no control, the seed's law and our schedule. The seed's law
  // runs with its hand-set gain on the sag IK, so that every run of a comparison has the same
  // nominal lengths and robot damping as the no-control one.
  const auto scenarios_start = Clock::now();
  {
    const int n = robot.num_cables();
    const Eigen::MatrixXd G = paper_gain * Eigen::MatrixXd::Identity(n, n);
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
    const IkMethod ik = report.context.ik;
    const Trajectory hold = Trajectory::Hold(Eigen::Vector3d::Zero(), kTrajectoryLimits.max_duration, "hold-centre");
    const GainSchedule paper_circle = ConstantGainSchedule(robot, trajectory, ik, ActuatorKind::kLength, 0.0, G, zero);
    const GainSchedule paper_smooth = ConstantGainSchedule(robot, smooth_start, ik, ActuatorKind::kLength, 0.0, G, zero);
    const GainSchedule paper_hold = ConstantGainSchedule(robot, hold, ik, ActuatorKind::kLength, 0.0, G, zero, 2);
    // Our gains at the schedule's first sample (the circle's start): the mode-limit chart's schedule.
    ScheduleWorkspace workspace(*ours);
    ScheduleEvaluation at(*ours);
    Evaluate(*ours, ours->s_min(), &workspace, &at);
    ScenarioStudyInputs scenario_in;
    scenario_in.model = &model;
    scenario_in.circle = trajectory;
    scenario_in.smooth_start = smooth_start;
    scenario_in.damping = {report.context.structural_alpha, report.context.structural_beta};
    scenario_in.actuator = ActuatorModel{ours->actuator(), ours->data().winch_lag};
    scenario_in.start_gains = Gains{at.K_T, at.K_L};
    scenario_in.ik = ik;
    scenario_in.participation_min = report.context.targets.participation_min;
    scenario_in.controllers.push_back({"none", "no control", "#000000", false, ControllerKind::kNone, ik,
                                       nullptr, nullptr, nullptr, ""});
    scenario_in.controllers.push_back({"paper", "seed's law (length, G = " + FormatSignificant(paper_gain, 3) + " m/N)",
                                       "#D55E00", false, ControllerKind::kPaper, ik, &paper_circle, &paper_smooth,
                                       &paper_hold, ""});
    const double residual_from = 5.0;
    scenario_in.start_at_rest = {
        MotionRow("none", in.uncontrolled_ours.label, in.uncontrolled_ours.result, residual_from),
        MotionRow("none_massless", in.uncontrolled_seed.label, in.uncontrolled_seed.result, residual_from),
        MotionRow("paper", in.paper.label, in.paper.result, residual_from)};
    scenario_in.start_at_rest[0].reference = 0;
    scenario_in.start_at_rest[1].reference = scenario_in.start_at_rest[2].reference = 1;
    // A column per goal: its stored schedule along the circle, its gains at the first sample frozen at
    // the hold point, and the circle from rest as the validation runs ours. Only max-damping has a
    // smooth-start schedule (designed above with the library's defaults); the report designs no other.
    struct GoalColumn {
      SynthesisGoal goal;
      const char* flag;
      const char* key;
      const char* colour;
      std::optional<GainSchedule> schedule, hold;
    };
    std::vector<GoalColumn> columns;
    std::vector<std::string> column_notes;
    columns.push_back({SynthesisGoal::kMaxDamping, "max-damping-schedule", "max_damping", "#0072B2", {}, {}});
    columns.push_back({SynthesisGoal::kMinVibration, "min-vibration-schedule", "min_vibration", "#009E73", {}, {}});
    for (GoalColumn& c : columns) {
      std::string note;
      c.schedule = LoadGoalSchedule(parser.String(c.flag), c.flag, c.goal, robot, trajectory, &note);
      if (!note.empty()) column_notes.push_back(note);
    }
    for (GoalColumn& c : columns) {
      if (!c.schedule) continue;
      ScheduleWorkspace cw(*c.schedule);
      ScheduleEvaluation c_at(*c.schedule);
      Evaluate(*c.schedule, c.schedule->s_min(), &cw, &c_at);
      c.hold = ConstantGainSchedule(robot, hold, ik, c.schedule->actuator(), c.schedule->data().winch_lag, c_at.K_T,
                                    c_at.K_L, 2);
      const bool damping = c.goal == SynthesisGoal::kMaxDamping;
      scenario_in.controllers.push_back(
          {c.key, GoalLabel(c.goal, *c.schedule), c.colour, false, ControllerKind::kSchedule, ik, &*c.schedule,
           damping && ours_smooth ? &*ours_smooth : nullptr, &*c.hold,
           damping ? "the synthesis along the smooth-start circle failed: " + smooth_note
                   : "no " + std::string(SynthesisGoalName(c.goal)) +
                         " schedule along the smooth-start circle (the report does not design one)"});
      SimulationOptions so;
      so.duration = duration > 0 ? duration : c.schedule->data().s_max - c.schedule->data().s_min;
      so.ik = ik;
      const SimulationResult run = Simulate(model, trajectory, {ControllerKind::kSchedule, &*c.schedule}, so);
      scenario_in.start_at_rest.push_back(MotionRow(c.key, scenario_in.controllers.back().label, run, residual_from));
      scenario_in.start_at_rest.back().reference = 0;
    }
    ScenarioStudyOptions scenario_options;
    scenario_options.residual_from = residual_from;
    if (scenario_duration > 0.0) {
      scenario_options.window = std::min(scenario_options.window, scenario_duration);
      scenario_options.gust_duration = std::min(scenario_options.gust_duration, scenario_duration);
      scenario_options.smooth_start_duration = std::min(smooth_start.duration(), scenario_duration);
    }
    in.scenarios = RunScenarioStudy(scenario_in, scenario_options);
    for (const std::string& note : column_notes) in.scenarios.notes.push_back(note);
    in.scenarios.notes.push_back(
        "Controllers: no control; the seed's law, the hand-set static tension feedback dL = -G dT of the "
        "study above, here on the " + std::string(IkMethodName(ik)) + " IK like the no-control runs; each "
        "goal's stored schedule (min-vibration: the default design): along the circle the stored schedule, held "
        "at the centre its gains at s = " + FormatSignificant(at.s_used, 3) + " s (designed at the circle's start, "
        "1 m away) frozen about the centre's nominal configuration (as `simulate` holds with a schedule); on the "
        "smooth start the max-damping column has a schedule designed now along the ramped circle (" +
        std::to_string(smooth_samples) + " samples, the library's defaults; the stored one follows the plain circle's s = t and would drive the EE along it from full "
        "speed)" + (ours_smooth ? "" : ": that synthesis failed, so the row is missing") + ".");
    if (!smooth_note.empty() && ours_smooth) {
      in.scenarios.notes.push_back("The smooth-start synthesis reported: " + smooth_note);
    }
    in.scenarios.notes.push_back(
        "Runs: the nonlinear FE model, the robot's own damping (as the study's runs), 1 kHz control; each "
        "disturbed run with its undisturbed twin. Hammer and payload at t = 1 s, figures over the " +
        FormatSignificant(scenario_options.window, 3) + " s after; gust over " +
        FormatSignificant(scenario_options.gust_duration, 3) + " s (seed 1). The LQR reference rows are the "
        "linear model at the centre with the design's assumed damping (beta = " +
        FormatSignificant(report.context.structural_beta, 3) + " s), its reductions against the same linear "
        "model without control; it applies to the held hammer only (the moving circle is time-varying, the "
        "payload step a static shift).");
  }
  in.timings_s.push_back({"smooth-start schedule designed (in the seed's lane)", smooth_time});
  in.timings_s.push_back({"scenarios: " + std::to_string(in.scenarios.scenarios.size()) +
                              " scenarios, LQR reference, mode limits (2 threads)",
                          Since(scenarios_start)});
  in.timings_s.push_back({"total", Since(start)});

  const std::string index = WriteStudyReport(out, in);
  std::printf("report: %s (%.1f s)\n", index.c_str(), Since(start));
  return 0;
}

const Registration kReport{{"report", "the seed's study side by side with ours, as an HTML report", &RunReport}};

}  // namespace
}  // namespace cdpm::cli
