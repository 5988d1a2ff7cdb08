// The stored paper-case workspace schedule (schedules/paper-workspace.json) passes every check of
// its validation (docs/validate-command.md, "Workspace schedules"):
// between the nodes (cell and face centres, 200 random points, and L₀ at every cell centre of the
// nominal grid) and in the three unseen-trajectory simulations. The figures are printed for the README's table (docs/model.md §10).
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "cdpm/design/workspace_validation.h"
#include "cdpm/runtime/workspace_schedule.h"

namespace cdpm {
namespace {

const std::string kStored = std::string(CDPM_SOURCE_DIR) + "/schedules/paper-workspace.json";

TEST(StoredWorkspaceValidation, PassesEveryCheck) {
  const WorkspaceSchedule schedule = LoadWorkspaceSchedule(kStored);
  WorkspaceValidationOptions options;
  options.threads = 2;
  const WorkspaceValidationReport report = ValidateWorkspaceSchedule(schedule, options);
  // Every check, the paper circle's residual rows included: the circle now starts smoothly
  // (WorkspaceValidationOptions::circle_ramp_time); its start from rest with the 0.63 m/s jump,
  // which no gains pass, is documented by circle_start_transient_test.
  for (const ValidationCheck& check : report.checks) {
    std::printf("%-50s %s value %.6g limit %.6g %s\n", check.name.c_str(), check.passed ? "ok    " : "FAILED",
                check.value, check.limit, check.detail.c_str());
    EXPECT_TRUE(check.passed) << check.name << ": " << check.detail;
  }
  for (const std::string& note : report.notes) std::printf("note: %s\n", note.c_str());
  EXPECT_GE(report.checks.size(), 23u);
}

}  // namespace
}  // namespace cdpm
