#pragma once
// What the workspace schedule's reader, writer and validation share (docs/schedule-format.md,
// "Workspace schedules"): the format's name and version, the root of every message path, the
// node path, and the design record's rules.
#include <string>

#include "cdpm/runtime/workspace_schedule.h"

namespace cdpm::detail {

constexpr int kWorkspaceFormatVersion = 1;
// Version 2: version 1 plus the nominal grid of L₀ (WorkspaceNominalGrid), written only by a
// schedule that has one, so a version-1 reader refuses it in one line instead of interpolating L₀
// on the coarse gain grid.
constexpr int kWorkspaceNominalGridVersion = 2;
constexpr const char* kWorkspaceFormatName = "cdpm-workspace-schedule";
constexpr const char* kWorkspaceRoot = "workspace_schedule";  // FromData's paths start here
constexpr const char* kAxisNames[3] = {"x", "y", "z"};
// Per axis: keeps nx · ny · nz and the file within the reader's 64 MiB for any N.
constexpr std::size_t kMaxAxisNodes = 1000;

inline std::string WorkspaceNodePath(std::size_t index) {
  return std::string(kWorkspaceRoot) + ".nodes[" + std::to_string(index) + "]";
}

// Throws InputError naming the field and the rule (same rules as the time schedule's record).
void ValidateWorkspaceDesignRecord(const std::string& path, const WorkspaceDesignRecord& record);

}  // namespace cdpm::detail
