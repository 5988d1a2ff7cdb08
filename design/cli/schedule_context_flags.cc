// ContextFromSchedule: flags first, then the schedule's design record, then today's defaults.
#include "schedule_context_flags.h"

#include "cdpm/design/number_format.h"
#include "cdpm/design/schedule_validation.h"
#include "cdpm/runtime/input_error.h"
#include "enum_choices.h"

namespace cdpm::cli {

std::string DescribeTrajectory(const Trajectory& trajectory) {
  return trajectory.name() + ", " + FormatSignificant(trajectory.duration(), 4) + " s" +
         (trajectory.periodic() ? " periodic" : "");
}

RunContext ContextFromSchedule(const ArgParser& parser, const GainSchedule* schedule,
                               const std::string& trajectory_flag, const std::string& ik_flag) {
  RunContext c;
  const bool has_record = schedule && schedule->data().design;
  const std::string& command = parser.command();
  std::optional<Trajectory> given;
  std::string given_path;
  if (parser.Has(trajectory_flag)) {
    given_path = parser.String(trajectory_flag);
    given = LoadTrajectoryFile(given_path);
  }
  if (has_record) {
    // The one reader of a schedule's context (the validation's).
    const ScheduleContext recorded = ReadScheduleContext(*schedule);
    if (given && given->ToJson() != recorded.trajectory.ToJson()) {
      throw InputError(command + ": --" + trajectory_flag + " " + given_path + " (" + DescribeTrajectory(*given) +
                       ") contradicts the schedule's design.trajectory (" + DescribeTrajectory(recorded.trajectory) +
                       "); omit --" + trajectory_flag + " to use the schedule's");
    }
    c.trajectory = recorded.trajectory;
    if (!given) c.notes.push_back("trajectory: " + DescribeTrajectory(c.trajectory) + " (the schedule's design.trajectory)");
    c.ik = recorded.ik;
    if (!parser.Has(ik_flag)) c.notes.push_back(std::string("IK: ") + IkMethodName(c.ik) + " (the schedule's design.ik)");
    c.assumed_alpha = recorded.structural_alpha;
    c.assumed_beta = recorded.structural_beta;
  } else {
    if (given) c.trajectory = *given;
    if (schedule) {
      // Files without a design record: today's defaults, said out loud.
      if (!given) {
        c.notes.push_back("trajectory: the schedule has no design record; assuming the paper circle (" +
                          DescribeTrajectory(c.trajectory) + "); give --" + trajectory_flag + " otherwise");
      }
      if (!parser.Has(ik_flag)) {
        c.notes.push_back(std::string("IK: the schedule has no design record; assuming ") + IkMethodName(c.ik) +
                          "; give --" + ik_flag + " otherwise");
      }
    }
  }
  if (parser.Has(ik_flag)) c.ik = kIkChoices.Parse(parser, ik_flag);
  return c;
}

}  // namespace cdpm::cli
