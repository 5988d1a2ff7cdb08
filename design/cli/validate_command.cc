// cdpm-design validate: checks a gain schedule against the robot it will run on
// (docs/validate-command.md). Exit 0 when every check passes, 1 otherwise.
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "arg_parser.h"
#include "cdpm/design/schedule_validation.h"
#include "cdpm/design/workspace_validation.h"
#include "cdpm/runtime/gain_schedule.h"
#include "cdpm/runtime/input_error.h"
#include "cdpm/runtime/robot_description.h"
#include "cdpm/runtime/workspace_schedule.h"
#include "command.h"
#include "enum_choices.h"
#include "option_limits.h"
#include "schedule_context_flags.h"
#include "workspace_mpi.h"

namespace cdpm::cli {
namespace {

int Validate(const std::string& path, const std::string& text, const std::optional<RobotDescription>& robot,
             ValidationOptions options, int random_points, bool json, const ArgParser& parser,
             JobDistribution* distribution);

int RunValidate(const std::vector<std::string>& args) {
  ArgParser parser(
      "validate",
      "Validates a gain schedule: (a) its robot fingerprint; (b) at every sample and between\n"
      "samples, with the runtime's interpolated gains and the nominal configuration recomputed,\n"
      "strict stability and the min EE damping and decay against the schedule's targets; (c)\n"
      "robustness (EE mass +-20 %, winch lag 10 and 20 ms, twice the elements per cable); (d) a\n"
      "nonlinear simulation of the trajectory with the schedule against the uncontrolled run.\n"
      "Prints a table and exits 1 when any check fails. Under mpirun, a workspace schedule's points\n"
      "and simulations run across the ranks and rank 0 prints (docs/cluster.md).");
  parser.AddOption("schedule", "FILE", "the gain-schedule file (docs/schedule-format.md)");
  parser.AddOption("robot", "FILE",
                   "the robot it will run on; default: the embedded paper robot when the schedule's\n"
                   "robot is named like it, else the schedule's own robot (integrity only)");
  parser.AddOption("trajectory", "FILE",
                   "the trajectory it runs along; default: the schedule's design.trajectory (refused\n"
                   "when it contradicts it), else as docs/validate-command.md says");
  parser.AddOption("ik", "METHOD", "the nominal configuration's IK: " + kIkChoices.List() +
                                       "; default: the schedule's design.ik, else as the docs say");
  parser.AddOption("between", "P", "evaluation points between neighbouring samples", "4");
  parser.AddOption("points", "K",
                   "workspace schedule: random evaluation points in the region (fixed seed), besides\n"
                   "the nodes and the cell and face centres",
                   "200");
  parser.AddOption("duration", "S",
                   "simulated time [s]; 0: the schedule's range (one period), twice it when the trajectory ends at rest",
                   "0");
  parser.AddFlag("no-robustness", "skip (c), the robustness variants");
  parser.AddFlag("no-simulation", "skip (d), the nonlinear simulation");
  parser.AddOption("threads", "T", "worker threads; 0: all cores (under mpirun: one job at a time per rank)", "0");
  parser.AddFlag("json", "print the result as one JSON object instead of the table");
  if (!parser.Parse(args)) return 0;

  const OptionLimits& lim = kOptionLimits;
  // The options first, naming the flag, before any file is read.
  ValidationOptions options;
  options.points_between_samples = parser.Integer("between", 1, lim.max_between);
  options.simulation_duration = parser.Number("duration", 0.0, lim.max_duration, "s");
  options.robustness = !parser.Flag("no-robustness");
  options.simulate = !parser.Flag("no-simulation");
  options.threads = parser.Integer("threads", 0, lim.max_threads);
  const int random_points = parser.Integer("points", 0, lim.max_samples);  // workspace schedules
  if (parser.Has("ik")) options.ik = kIkChoices.Parse(parser, "ik");
  const std::string path = parser.String("schedule");
  const std::string text = ReadScheduleFile(path);
  std::optional<RobotDescription> robot;
  if (parser.Has("robot")) robot = LoadRobotFile(parser.String("robot"));
  const bool json = parser.Flag("json");
  // Under mpirun a workspace schedule's points and simulations go across the ranks
  // (docs/cluster.md); rank 0 prints, every rank returns the same status.
  std::unique_ptr<JobDistribution> mpi;
  if (StartedByMpiLauncher()) mpi = JoinMpiWorld("validate");
  if (mpi && mpi->processes() > 1) {
    return RunOnThisRank("validate", *mpi, [&] { return Validate(path, text, robot, options, random_points, json,
                                                                parser, mpi.get()); });
  }
  return Validate(path, text, robot, options, random_points, json, parser, nullptr);
}

// The checks of a schedule file's `text`, printed (on the root process of `distribution`).
int Validate(const std::string& path, const std::string& text, const std::optional<RobotDescription>& robot,
             ValidationOptions options, int random_points, bool json, const ArgParser& parser,
             JobDistribution* distribution) {
  const bool root = distribution == nullptr || distribution->process() == 0;
  std::vector<ValidationCheck> checks{CheckScheduleFingerprint(text, robot ? &*robot : nullptr)};
  std::vector<std::string> notes;
  double wall_time = 0.0;
  if (checks.front().passed && IsWorkspaceScheduleText(text)) {
    // A workspace schedule (docs/validate-command.md, "Workspace schedules").
    if (parser.Has("trajectory") || parser.Has("ik")) {
      throw InputError("validate: --trajectory and --ik do not apply to a workspace schedule (its design record "
                       "names the IK; the trajectories are the validation's own)");
    }
    const WorkspaceSchedule schedule = ParseWorkspaceSchedule(text, path);
    WorkspaceValidationOptions workspace_options;
    workspace_options.random_points = random_points;
    workspace_options.simulate = options.simulate;
    workspace_options.threads = options.threads;
    if (options.robustness) notes.push_back("robustness variants: not run for a workspace schedule (not implemented)");
    const WorkspaceValidationReport report = ValidateWorkspaceSchedule(schedule, workspace_options, distribution);
    checks.insert(checks.end(), report.checks.begin(), report.checks.end());
    notes.insert(notes.end(), report.notes.begin(), report.notes.end());
    char timing[160];
    std::snprintf(timing, sizeof(timing), "wall time: closed loop %.2f s, simulation %.2f s", report.scan_time_s,
                  report.simulation_time_s);
    notes.push_back(timing);
    wall_time = report.wall_time_s;
  } else if (checks.front().passed) {
    if (distribution != nullptr) {
      throw InputError("validate: a time schedule is validated by one process; run it without mpirun (only a "
                       "workspace schedule's validation is distributed, docs/cluster.md)");
    }
    const GainSchedule schedule = ParseGainSchedule(text, path);
    // A given trajectory must agree with the design record; without a record it replaces the
    // reconstructed one (ReadScheduleContext's notes say what is assumed otherwise).
    if (parser.Has("trajectory")) {
      const RunContext given = ContextFromSchedule(parser, &schedule);
      if (!schedule.data().design) options.trajectory = given.trajectory;
    }
    const ValidationReport report = ValidateSchedule(schedule, options);
    checks.insert(checks.end(), report.checks.begin(), report.checks.end());
    notes = report.context.notes;
    char timing[160];
    std::snprintf(timing, sizeof(timing), "wall time: closed loop %.2f s, robustness %.2f s, simulation %.2f s",
                  report.scan_time_s, report.robustness_time_s, report.simulation_time_s);
    notes.push_back(timing);
    wall_time = report.wall_time_s;
  } else {
    notes.push_back("the fingerprint check failed: the other checks were not run");
  }

  bool passed = true;
  for (const auto& c : checks) passed = passed && c.passed;
  if (!root) return passed ? 0 : 1;
  if (distribution != nullptr) notes.push_back(std::to_string(distribution->processes()) + " MPI processes");
  if (json) {
    std::fputs(ValidationJson(checks, notes, wall_time).c_str(), stdout);
  } else {
    std::printf("schedule: %s\n", path.c_str());
    for (const auto& note : notes) std::printf("  %s\n", note.c_str());
    std::fputs(ValidationTable(checks).c_str(), stdout);
    std::printf("validation took %.2f s\n", wall_time);
  }
  if (!passed) {
    for (const auto& c : checks) {
      if (!c.passed) std::fprintf(stderr, "cdpm-design validate: FAILED %s\n", c.name.c_str());
    }
  }
  return passed ? 0 : 1;
}

const Registration kValidate{{"validate", "check a gain schedule: fingerprint, closed loop, robustness, simulation",
                              &RunValidate}};

}  // namespace
}  // namespace cdpm::cli
