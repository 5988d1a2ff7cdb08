#pragma once
// The --region branch of `cdpm-design synthesize` (docs/synthesize-command.md, "Workspace
// schedules"): a workspace schedule over a box instead of a schedule along a trajectory.
#include <string>

#include "arg_parser.h"
#include "cdpm/design/schedule_synthesis.h"
#include "cdpm/runtime/robot_description.h"

namespace cdpm::cli {

// Declares --region, --workspace, --grid, --nominal-grid, --no-warm-start and --workspace-nominal on the synthesize parser.
void AddWorkspaceOptions(ArgParser* parser);
// True when the command asks for a workspace schedule (--region or --workspace).
bool WantsWorkspaceSchedule(const ArgParser& parser);
// Runs the design with the trajectory synthesis' `options` (already validated) and writes
// `out_path` atomically unless a node fails; returns the exit code.
int RunWorkspaceSynthesize(const ArgParser& parser, const RobotDescription& robot,
                           const DesignOptions& options, const std::string& out_path, bool json);

}  // namespace cdpm::cli
