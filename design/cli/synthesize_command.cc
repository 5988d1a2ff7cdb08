// cdpm-design synthesize: from a robot and a trajectory to a gain schedule (docs/synthesize-command.md).
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <nlohmann/json.hpp>
#include <thread>

#include "arg_parser.h"
#include "cdpm/design/number_format.h"
#include "cdpm/design/schedule_synthesis.h"
#include "cdpm/design/scheduled_gains.h"
#include "cdpm/design/start_from_rest.h"
#include "cdpm/runtime/gain_schedule.h"
#include "cdpm/runtime/input_error.h"
#include "command.h"
#include "default_goal.h"
#include "enum_choices.h"
#include "option_limits.h"
#include "workspace_synthesize.h"

namespace cdpm::cli {
namespace {

// Progress on stderr: a bar redrawn in place on a terminal, plain lines (phase start, every 25%)
// otherwise, so logs stay short.
class ProgressPrinter final {
 public:
  ProgressPrinter() : tty_(::isatty(STDERR_FILENO) == 1) {}

  void operator()(const DesignProgress& p) {
    if (tty_) {
      constexpr int kWidth = 30;
      const int filled = p.total > 0 ? kWidth * p.done / p.total : kWidth;
      std::fprintf(stderr, "\r%-11s [%s%s] %d/%d", p.phase, std::string(filled, '#').c_str(),
                   std::string(kWidth - filled, '.').c_str(), p.done, p.total);
      if (p.done == p.total) std::fputc('\n', stderr);
      std::fflush(stderr);
      return;
    }
    const int quarter = p.total > 0 ? 4 * p.done / p.total : 4;
    if (p.done == 0 || quarter != last_quarter_) {
      std::fprintf(stderr, "synthesize: %s %d/%d\n", p.phase, p.done, p.total);
    }
    last_quarter_ = quarter;
  }

 private:
  bool tty_;
  int last_quarter_ = -1;
};

// The provenance date: SOURCE_DATE_EPOCH (reproducible regeneration) when set, else now.
std::string ProvenanceDate() {
  const char* epoch = std::getenv("SOURCE_DATE_EPOCH");
  if (epoch == nullptr || *epoch == '\0') return {};
  char* end = nullptr;
  const long long seconds = std::strtoll(epoch, &end, 10);
  if (*end != '\0' || seconds < 0) {
    throw InputError(std::string("SOURCE_DATE_EPOCH = ") + epoch + ": expected seconds since 1970");
  }
  return IsoDateUtc(static_cast<std::time_t>(seconds));
}

double Finite(double x) { return std::isfinite(x) ? x : std::nan(""); }

void PrintTable(const ScheduleDesign& design, std::FILE* out) {
  std::fprintf(out, "%4s %9s %10s %13s %14s %10s %6s  %s\n", "k", "s [s]", "min EE z",
               "min EE s[1/s]", "abscissa[1/s]", "|K| [1/s]", "iter", "status");
  double z_min = INFINITY, z_max = -INFINITY, s_min = INFINITY, s_max = -INFINITY;
  double abscissa = -INFINITY;
  for (std::size_t k = 0; k < design.samples.size(); ++k) {
    const SampleDesign& s = design.samples[k];
    const ClosedLoopFigures& f = s.figures;
    std::string notes = ToString(s.status);
    if (s.smoothed) notes += ", smoothed";
    std::fprintf(out, "%4zu %9.4f %10.4f %13.4f %14.4e %10.4g %6d  %s\n", k, s.s, f.min_ee_damping,
                 f.min_ee_decay, f.spectral_abscissa, s.gain_norm, s.iterations, notes.c_str());
    z_min = std::min(z_min, f.min_ee_damping);
    z_max = std::max(z_max, f.min_ee_damping);
    s_min = std::min(s_min, f.min_ee_decay);
    s_max = std::max(s_max, f.min_ee_decay);
    abscissa = std::max(abscissa, f.spectral_abscissa);
  }
  double mid_z = INFINITY, mid_s = INFINITY, mid_abscissa = -INFINITY;
  for (const MidpointCheck& m : design.midpoints) {
    mid_z = std::min(mid_z, m.figures.min_ee_damping);
    mid_s = std::min(mid_s, m.figures.min_ee_decay);
    mid_abscissa = std::max(mid_abscissa, m.figures.spectral_abscissa);
  }
  std::fprintf(out,
               "samples: min EE damping %.4f .. %.4f, min EE decay %.4f .. %.4f 1/s, "
               "max spectral abscissa %.3e 1/s\n",
               z_min, z_max, s_min, s_max, abscissa);
  std::fprintf(out,
               "between samples (interpolated gains): min EE damping %.4f, min EE decay %.4f 1/s, "
               "max spectral abscissa %.3e 1/s\n",
               mid_z, mid_s, mid_abscissa);
  const auto& t = design.wall_time_s;
  std::fprintf(out,
               "wall time %.2f s on %d thread(s) (nominal %.2f, synthesis %.2f, smoothing %.2f, "
               "validation %.2f)\n",
               t.total, design.threads, t.nominal, t.synthesis, t.smoothing, t.validation);
}

std::string SampleList(const std::vector<int>& list) {
  std::string text;
  for (int k : list) text += (text.empty() ? "" : " ") + std::to_string(k);
  return text.empty() ? "-" : text;
}

// --verbose: the re-solves of the smoothing and the repair, the phases whose cost they are.
void PrintResolves(const ScheduleDesign& design, std::FILE* out) {
  for (const ScheduleDesign::ResolveRound& r : design.resolves) {
    if (std::string(r.phase) == "smoothing") {
      std::fprintf(out, "smoothing pass %d colour %d: rough [%s], better neighbour [%s]; ",
                   r.pass + 1, r.colour, SampleList(r.rough).c_str(), SampleList(r.better).c_str());
    } else {
      std::fprintf(out, "repair round %d: failing intervals [%s]; ", r.pass + 1,
                   SampleList(r.failing).c_str());
    }
    const auto not_continued = std::count_if(r.solves.begin(), r.solves.end(),
                                             [](const auto& solve) { return solve.not_continued; });
    std::fprintf(out, "%d solved (%d not continued on the full model), %d reused; accepted [%s]; %.2f s\n",
                 r.solved, static_cast<int>(not_continued), r.reused, SampleList(r.accepted).c_str(), r.wall_s);
    for (const ScheduleDesign::ResolveRound::Solve& solve : r.solves) {
      std::fprintf(out, "  sample %d: %.2f s, %d decompositions%s\n", solve.sample, solve.wall_s,
                   solve.evaluations, solve.full_model ? ", continued on the full model"
                   : solve.not_continued ? ", failed on the reduced model (not continued)" : "");
    }
  }
}

std::string SummaryJson(const ScheduleDesign& design, const std::string& out_path) {
  nlohmann::json samples = nlohmann::json::array();
  for (const SampleDesign& s : design.samples) {
    samples.push_back({{"s", s.s},
                       {"min_ee_damping", Finite(s.figures.min_ee_damping)},
                       {"min_ee_decay", Finite(s.figures.min_ee_decay)},
                       {"spectral_abscissa", Finite(s.figures.spectral_abscissa)},
                       {"gain_norm", s.gain_norm}});
  }
  nlohmann::json between = nlohmann::json::array();
  for (const MidpointCheck& m : design.midpoints) {
    between.push_back({{"s", m.s},
                       {"min_ee_damping", Finite(m.figures.min_ee_damping)},
                       {"min_ee_decay", Finite(m.figures.min_ee_decay)},
                       {"spectral_abscissa", Finite(m.figures.spectral_abscissa)}});
  }
  const ScheduleProvenance& prov = design.schedule.provenance;
  nlohmann::json summary = {{"samples", std::move(samples)},
                            {"between_samples", std::move(between)},
                            {"wall_time_s", design.wall_time_s.total},
                            {"solver", prov.solver},
                            {"goal", prov.goal},
                            {"threads", design.threads},
                            {"structural_beta", design.structural_beta},
                            {"structural_damping_assumed", design.structural_damping_assumed},
                            {"ok", design.ok()},
                            {"failures", design.failures},
                            {"notes", design.notes},
                            {"out", design.ok() ? nlohmann::json(out_path) : nlohmann::json()}};
  return summary.dump(2) + "\n";
}

// min-vibration along a trajectory: μ of the continuity term (SynthesisOptions::vibration_continuity,
// whose 0.1 suits one configuration). With 0.1 the 40-sample circle's chain wandered between
// branches of the flat H2 optimum (gain changes up to 84 % per sample, ζ dips to 0.17 between
// samples, mean J 1.46e-3); with 100 it stays on one (changes <= 3 %, dips <= 3e-4, mean J
// 1.09e-3): docs/synthesis.md, "Gain continuity of the min-vibration goal".
constexpr double kScheduleVibrationContinuity = 100.0;
// min-vibration with the rate actuator: w_T [m/N] of the start transient's EE-end tensions
// (VibrationWeights::tension, whose 0 leaves z as it was). Without it the 40-sample circle's run
// from rest slackens cables 3 and 4 (19 events, the winches pay out too fast for too long); the
// smallest weight of the sweep 3e-4 / 5e-4 / 6e-4 / 7e-4 / 1e-3 whose run keeps >= 10 % of the
// reference tension (17.5 N of 145 N; 5e-4 keeps 5.8 N): docs/synthesis.md, "Slack at the start".
constexpr double kScheduleVibrationTensionWeight = 6e-4;


// validate runs the schedule from rest: say now when the trajectory's start will slack a cable
// there, whatever the gains (start_from_rest.h). The schedule is written all the same.
void WarnIfAStartFromRestSlacks(const RobotDescription& robot, const Trajectory& trajectory,
                                const DesignOptions& options, const ScheduleData& schedule) {
  if (robot.platform) return;  // the prediction is for point-mass robots (start_from_rest.h)
  const StructuralDamping damping{schedule.provenance.structural_alpha, schedule.provenance.structural_beta};
  const std::optional<StartFromRest> start =
      PredictStartFromRest(FeModel(robot), trajectory, options.ik, damping,
                           ActuatorModel{schedule.actuator, schedule.winch_lag}, GainsOf(schedule.samples.front()));
  if (!start) return;
  const std::string warning = StartFromRestWarning(*start, robot.tension_min);
  if (!warning.empty()) std::fprintf(stderr, "synthesize: warning: %s\n", warning.c_str());
}

int RunSynthesize(const std::vector<std::string>& args) {
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  const DesignOptions defaults;
  ArgParser parser(
      "synthesize",
      "Designs a vibration-damping gain schedule along a trajectory: inverse kinematics and\n"
      "linearisation at K samples, static output-feedback gains per sample (warm-started chain,\n"
      "smoothing pass), every figure recomputed independently, at the samples and between them.\n"
      "Writes the schedule file (docs/schedule-format.md) atomically. Defaults: the paper case.");
  parser.AddOption("robot", "FILE", "robot file (docs/robot-format.md); default: the paper case");
  parser.AddOption("trajectory", "FILE",
                   "trajectory file (docs/trajectory-format.md); default: the seed's circle");
  parser.AddOption("samples", "K", "samples along the trajectory (periodic: end not repeated)",
                   std::to_string(defaults.samples));
  parser.AddOption("ik", "METHOD", "inverse kinematics: " + kIkChoices.List() + " (" +
                       IkMethodName(IkMethod::kMassless) + ": the seed's)",
                   IkMethodName(defaults.ik));
  parser.AddOption("actuator", "KIND",
                   "actuator: " + kActuatorChoices.List() + " (" +
                       ActuatorKindName(ActuatorKind::kLength) + ": the seed's)",
                   ActuatorKindName(defaults.actuator.kind));
  parser.AddOption("winch-lag", "TAU", "first-order winch lag tau [s] (rate only)", "0");
  parser.AddOption("goal", "GOAL",
                   kGoalChoices.List() + "; default: min-vibration along a trajectory (it beats "
                   "max-damping on 14 of issue 10's 15 paper-case figures), max-damping for a workspace "
                   "schedule, a rigid platform or --baseline (docs/synthesize-command.md, \"The default goal\")");
  parser.AddOption("structure", "S", "structure of K_T: " + kStructureChoices.List(),
                   GainStructureName(defaults.synthesis.structure));
  parser.AddOption("sensors", "LIST",
                   "measured outputs fed back besides the winch offsets: ee-tension[,anchor-tension]"
                   "[,ee-velocity] (docs/synthesis.md, \"Sensor sets\")",
                   defaults.synthesis.sensors.ListName());
  parser.AddOption("beta", "B",
                   "Rayleigh beta [s] of the structural damping; default: the robot's, or 1e-5 "
                   "when the robot has none and the actuator is rate");
  parser.AddOption("solver", "NAME", kSolverChoices.List(), SolverBackendName(defaults.synthesis.solver));
  parser.AddOption("decay-min", "SIGMA",
                   "max-damping, min-vibration: decay rate floor on EE modes [1/s]; default: derived "
                   "from the robot, min(0.5, 0.1 x the slowest open-loop EE mode's rad/s) (docs/synthesis.md)");
  parser.AddOption("damping-target", "ZETA",
                   "max-decay, min-effort, min-vibration: damping floor on EE modes (default " +
                       FormatSignificant(defaults.synthesis.damping_target, 6) +
                       "; min-vibration: " + FormatSignificant(kMinVibrationDampingFloor, 6) + ")");
  parser.AddOption("reach-margin", "M",
                   "where a sample misses decay-min or damping-target, lower that target to M x "
                   "what tension feedback reaches there (docs/synthesis.md, \"Targets the winches "
                   "can reach\"; suggested " + FormatSignificant(kReachMargin, 6) +
                       "; 0: never, a target out of reach fails the design)",
                   "0");
  parser.AddOption("participation-min", "PI",
                   "EE participation of an EE mode; default: derived from the robot, min(0.2, half "
                   "the least largest open-loop EE participation over the samples)");
  parser.AddOption("gain-bound", "G", "bound on the normalised tension gains |K_T d_ref|",
                   FormatSignificant(defaults.synthesis.gain_bound, 6));
  parser.AddOption("leak-min", "KL", "lower bound of the leak gains K_L,i [1/s] (rate)",
                   FormatSignificant(defaults.synthesis.leak_min, 6));
  parser.AddOption("leak-max", "KL", "upper bound of the leak gains K_L,i [1/s] (rate; = leak-min: fixed)",
                   FormatSignificant(defaults.synthesis.leak_max, 6));
  parser.AddOption("tie-tolerance", "DZ",
                   "max-damping: the min-norm second run keeps min zeta >= zeta* - DZ (0: skip it)",
                   FormatSignificant(defaults.synthesis.tie_tolerance, 6));
  parser.AddOption("rate-weight", "WU",
                   "min-vibration: weight w_u [s] of the commanded winch rate in z (length: of the "
                   "offset)",
                   FormatSignificant(defaults.synthesis.vibration.rate, 6));
  parser.AddOption("offset-weight", "WL", "min-vibration: weight w_L [-] of the winch offsets in z",
                   FormatSignificant(defaults.synthesis.vibration.offset, 6));
  parser.AddOption("tension-weight", "WT",
                   "min-vibration, rate: weight w_T [m/N] of the start transient's EE-end tension "
                   "variations in z (docs/synthesis.md, \"Slack at the start\"; 0: none); default: " +
                       FormatSignificant(kScheduleVibrationTensionWeight, 6) + " for rate, 0 for length");
  parser.AddOption("impulse-weights", "WX,WY,WZ",
                   "min-vibration: weights of the unit EE force impulses along x, y, z (0: drop)",
                   FormatSignificant(defaults.synthesis.vibration.impulse_x, 6) + "," +
                       FormatSignificant(defaults.synthesis.vibration.impulse_y, 6) + "," +
                       FormatSignificant(defaults.synthesis.vibration.impulse_z, 6));
  parser.AddOption("start-weight", "WS",
                   "min-vibration: weight of the trajectory's quasi-static start direction (0: drop)",
                   FormatSignificant(defaults.synthesis.vibration.start, 6));
  parser.AddOption("continuity", "MU",
                   "min-vibration: weight of the pull of each sample toward its warm start "
                   "(docs/synthesis.md, \"Gain continuity of the min-vibration goal\"; 0: none)",
                   FormatSignificant(kScheduleVibrationContinuity, 6));
  parser.AddOption("max-iterations", "N", "per optimiser run",
                   std::to_string(defaults.synthesis.max_iterations));
  parser.AddOption("interpolation", "KIND",
                   "runtime interpolation of the gains: " + kInterpolationChoices.List(),
                   InterpolationName(defaults.interpolation));
  parser.AddOption("nominal-interpolation", "KIND",
                   "runtime interpolation of lengths, tensions, EE position: " +
                       kInterpolationChoices.List(),
                   InterpolationName(defaults.nominal_interpolation));
  parser.AddFlag("baseline", "the plain baseline instead: one decentralised gain K_T = g I "
                             "(1-D scan) with a fixed leak");
  parser.AddOption("length-tolerance", "M",
                   "where the tension bounds' active set changes, samples are inserted where the "
                   "interpolated nominal lengths miss the IK by more than M [m] (0: never; docs/synthesis.md)",
                   FormatShortest(defaults.nominal_length_tolerance));
  parser.AddOption("baseline-leak", "KL", "baseline's fixed leak K_L [1/s]",
                   FormatSignificant(defaults.baseline_leak, 6));
  parser.AddOption("threads", "T", "worker threads (the result does not depend on it)",
                   std::to_string(cores));
  AddWorkspaceOptions(&parser);
  parser.AddOption("out", "FILE", "the schedule file to write (required)");
  parser.AddFlag("json", "print a JSON summary on stdout (the table goes to stderr)");
  parser.AddFlag("verbose", "print what each smoothing colour and repair round re-solved, and why, on stderr");
  if (!parser.Parse(args)) return 0;
  if (!parser.Has("out")) throw InputError("--out: required (the schedule file to write)");
  const OptionLimits& lim = kOptionLimits;
  const std::string out_path = parser.String("out");
  CheckOutputFilePath(out_path, "out");  // before the work, not after it

  const RobotDescription robot =
      parser.Has("robot") ? LoadRobotFile(parser.String("robot")) : PaperRobot();
  const Trajectory trajectory =
      parser.Has("trajectory") ? LoadTrajectoryFile(parser.String("trajectory")) : PaperCircle();
  DesignOptions options;
  options.samples = parser.Integer("samples", 2, lim.max_samples);
  options.ik = kIkChoices.Parse(parser, "ik");
  options.actuator.kind = kActuatorChoices.Parse(parser, "actuator");
  options.actuator.winch_lag = parser.Number("winch-lag", 0.0, lim.max_winch_lag, "s");
  SynthesisOptions& synthesis = options.synthesis;
  synthesis.goal = parser.Given("goal")
                       ? kGoalChoices.Parse(parser, "goal")
                       : DefaultGoal(WantsWorkspaceSchedule(parser), robot.platform.has_value(),
                                     parser.Flag("baseline"));
  synthesis.structure = kStructureChoices.Parse(parser, "structure");
  synthesis.solver = kSolverChoices.Parse(parser, "solver");
  synthesis.sensors = SensorSetFromList(parser.String("sensors"), "synthesize: --sensors");
  const bool vibration = synthesis.goal == SynthesisGoal::kMinVibration;
  // Not given: derived from the robot by the design (design_targets.h), stated in its notes.
  options.derive_decay_min = !parser.Has("decay-min");
  if (!options.derive_decay_min) synthesis.decay_min = parser.Number("decay-min", 0.0, lim.max_rate_gain, "1/s");
  synthesis.damping_target =
      parser.Has("damping-target")
          ? parser.Number("damping-target", 0.0, 1.0)
          : (vibration ? kMinVibrationDampingFloor : defaults.synthesis.damping_target);
  synthesis.vibration.rate = parser.Number("rate-weight", 0.0, lim.max_gain_bound, "s");
  synthesis.vibration.offset = parser.Number("offset-weight", 0.0, lim.max_gain_bound);
  synthesis.vibration.tension =
      parser.Given("tension-weight") ? parser.Number("tension-weight", 0.0, lim.max_gain_bound, "m/N")
      : options.actuator.kind == ActuatorKind::kRate ? kScheduleVibrationTensionWeight
                                                     : 0.0;
  const Eigen::VectorXd impulse = parser.Numbers("impulse-weights", 3, lim.max_gain_bound);
  if (impulse.minCoeff() < 0.0) {
    throw InputError("synthesize: --impulse-weights " + parser.String("impulse-weights") +
                     ": expected three numbers >= 0");
  }
  synthesis.vibration.impulse_x = impulse(0);
  synthesis.vibration.impulse_y = impulse(1);
  synthesis.vibration.impulse_z = impulse(2);
  synthesis.vibration.start = parser.Number("start-weight", 0.0, lim.max_gain_bound);
  synthesis.vibration_continuity = parser.Number("continuity", 0.0, lim.max_gain_bound);
  options.reach_margin = parser.Number("reach-margin", 0.0, 1.0);
  options.derive_participation_min = !parser.Has("participation-min");
  if (!options.derive_participation_min) {
    synthesis.participation_min = parser.Number("participation-min", 0.0, 1.0);
  }
  synthesis.gain_bound = parser.Number("gain-bound", 0.0, lim.max_gain_bound);
  synthesis.leak_min = parser.Number("leak-min", 0.0, lim.max_rate_gain, "1/s");
  synthesis.leak_max = parser.Number("leak-max", 0.0, lim.max_rate_gain, "1/s");
  synthesis.tie_tolerance = parser.Number("tie-tolerance", 0.0, 1.0);
  synthesis.max_iterations = parser.Integer("max-iterations", 1, lim.max_iterations);
  if (parser.Has("beta")) options.structural_beta = parser.Number("beta", 0.0, lim.max_beta, "s");
  options.interpolation = kInterpolationChoices.Parse(parser, "interpolation");
  options.nominal_interpolation = kInterpolationChoices.Parse(parser, "nominal-interpolation");
  options.nominal_length_tolerance = parser.Number("length-tolerance", 0.0, 1.0, "m");
  options.baseline = parser.Flag("baseline");
  options.baseline_leak = parser.Number("baseline-leak", 0.0, lim.max_rate_gain, "1/s");
  options.threads = parser.Integer("threads", 1, lim.max_threads);
  options.date = ProvenanceDate();
  const bool json = parser.Flag("json");
  if (synthesis.leak_max < synthesis.leak_min) {
    throw InputError("synthesize: --leak-max " + parser.String("leak-max") + ": must be >= --leak-min " +
                     parser.String("leak-min"));
  }
  // Every option is checked before the first line of output, naming the flag.
  ValidateNamingFlags(
      "synthesize", [&] { options.Validate(); },
      {{"actuator.winch_lag", "winch-lag"}, {"design.samples", "samples"}, {"design.reach_margin", "reach-margin"}, {"design.threads", "threads"},
       {"design.structural_beta", "beta"}, {"design.baseline_leak", "baseline-leak"},
       {"synthesis.participation_min", "participation-min"}, {"synthesis.decay_min", "decay-min"},
       {"synthesis.damping_target", "damping-target"}, {"synthesis.gain_bound", "gain-bound"},
       {"synthesis.leak_min", "leak-min"}, {"synthesis.leak_max", "leak-max"},
       {"synthesis.tie_tolerance", "tie-tolerance"}, {"synthesis.max_iterations", "max-iterations"},
       {"synthesis.vibration.start", "start-weight"}, {"design.synthesis.vibration.tension", "tension-weight"},
       {"synthesis.vibration_continuity", "continuity"}});
  const bool extended_sensors = synthesis.sensors != SensorSet{};
  if (extended_sensors && options.baseline) {
    throw InputError("synthesize: --sensors " + parser.String("sensors") +
                     ": the baseline feeds back the EE-end tensions alone (use --sensors ee-tension)");
  }
  if (synthesis.sensors.ee_velocity && WantsWorkspaceSchedule(parser)) {
    throw InputError("synthesize: --sensors " + parser.String("sensors") +
                     ": workspace schedules (--region) take ee-tension and anchor-tension (the "
                     "position-scheduled step has no reference velocity)");
  }
  if (extended_sensors) {
    std::fprintf(stderr, "synthesize: sensors %s (and the winch offsets)\n",
                 synthesis.sensors.ListName().c_str());
  }
  if (WantsWorkspaceSchedule(parser) && robot.platform) {
    throw InputError("synthesize: --region/--workspace: workspace schedules are for point-mass robots (version 1) "
                     "in this version; a rigid platform's schedule is designed along a trajectory (--trajectory)");
  }
  if (WantsWorkspaceSchedule(parser)) return RunWorkspaceSynthesize(parser, robot, options, out_path, json);
  // Working memory: the linear models at the samples and between them (mass, stiffness,
  // damping and their products, dense ndof x ndof).
  const double ndof = 3.0 * robot.num_cables() * (robot.elements_per_cable - 1) + (robot.platform ? 6.0 : 3.0);
  const double memory = 2.0 * options.samples * 6.0 * ndof * ndof * sizeof(double);
  if (memory > lim.max_memory_bytes) {
    char message[256];
    std::snprintf(message, sizeof message,
                  "synthesize: --samples %d with %g degrees of freedom needs about %.1f GiB, more "
                  "than the limit of 4 GiB; use fewer samples or elements",
                  options.samples, ndof, memory / (1ull << 30));
    throw InputError(message);
  }

  std::fprintf(stderr, "synthesize: %s, trajectory %s (%s, %g s), %d samples, %s, %s actuator, "
               "goal %s, %s K_T, solver %s, %d thread(s)\n",
               robot.name.empty() ? "robot" : robot.name.c_str(), trajectory.name().c_str(),
               trajectory.periodic() ? "periodic" : "open", trajectory.duration(), options.samples,
               IkMethodName(options.ik), ActuatorKindName(options.actuator.kind),
               options.baseline ? "baseline" : SynthesisGoalName(synthesis.goal),
               GainStructureName(synthesis.structure),
               options.baseline ? "scan" : SolverBackendName(synthesis.solver), options.threads);
  ProgressPrinter printer;
  const ScheduleDesign design =
      DesignSchedule(robot, trajectory, options, [&](const DesignProgress& p) { printer(p); });
  for (const std::string& note : design.notes) std::fprintf(stderr, "note: %s\n", note.c_str());
  if (parser.Flag("verbose")) PrintResolves(design, stderr);

  PrintTable(design, json ? stderr : stdout);
  if (json) std::fputs(SummaryJson(design, out_path).c_str(), stdout);
  if (design.ok()) WarnIfAStartFromRestSlacks(robot, trajectory, options, design.schedule);
  if (!design.ok()) {
    for (const std::string& f : design.failures) std::fprintf(stderr, "failed: %s\n", f.c_str());
    std::fprintf(stderr,
                 "cdpm-design synthesize: error: %zu sample(s) or interval(s) fail; %s not written\n",
                 design.failures.size(), out_path.c_str());
    if (options.reach_margin == 0.0)
      std::fprintf(stderr, "synthesize: if a target is beyond what the winches can reach, "
                           "--reach-margin %g lowers it to a share of what they do reach "
                           "(docs/synthesis.md)\n", kReachMargin);
    return 1;
  }
  SaveGainSchedule(GainSchedule::FromData(design.schedule), out_path);
  std::fprintf(stderr, "synthesize: wrote %s\n", out_path.c_str());
  return 0;
}

const Registration kSynthesize{
    {"synthesize", "design a gain schedule along a trajectory (the paper case by default)",
     &RunSynthesize}};

}  // namespace
}  // namespace cdpm::cli
