#pragma once
// The context a command runs a schedule in (docs/simulate-command.md, "context from the
// schedule"): the trajectory and IK method from the flags when given, else from the schedule's
// design record through ReadScheduleContext, else today's defaults (the paper circle, sag) with a
// note saying so. A --trajectory that contradicts the recorded one is refused.
#include <optional>
#include <string>
#include <vector>

#include "arg_parser.h"
#include "cdpm/design/inverse_kinematics.h"
#include "cdpm/design/trajectory.h"
#include "cdpm/runtime/gain_schedule.h"

namespace cdpm::cli {

struct RunContext {
  Trajectory trajectory = PaperCircle();
  IkMethod ik = IkMethod::kSag;
  // The structural damping the design assumed (provenance.structural_damping); only with a record.
  std::optional<double> assumed_alpha, assumed_beta;
  std::vector<std::string> notes;  // what was taken from where, or assumed
};

// "line, 8 s" or "paper-circle, 10 s periodic".
std::string DescribeTrajectory(const Trajectory& trajectory);

// Reads the flags `trajectory_flag` (a trajectory file) and `ik_flag` (no default: absent means
// "from the schedule") of `parser`. `schedule` may be null (no schedule: flags or defaults).
// Throws InputError "<command>: --trajectory F (name, T s) contradicts the schedule's
// design.trajectory (name, T s); omit --trajectory to use the schedule's" when the given
// trajectory's canonical JSON (Trajectory::ToJson) differs from the recorded one.
RunContext ContextFromSchedule(const ArgParser& parser, const GainSchedule* schedule,
                               const std::string& trajectory_flag = "trajectory",
                               const std::string& ik_flag = "ik");

}  // namespace cdpm::cli
