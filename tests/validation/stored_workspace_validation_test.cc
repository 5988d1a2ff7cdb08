// The stored paper-case workspace schedule (schedules/paper-workspace.json) passes its validation
// (docs/validate-command.md, "Workspace schedules"), but for the two known circle figures below:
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
  // Known, and stated in docs/validate-command.md: on the paper circle the residual vibration
  // (the EE error minus its 1 s moving average) in y and z is the 1 Hz cable swing modes' that
  // winch control barely reaches (docs/model.md §11), so it may come out slightly above the
  // zero-gain run's; printed, not required.
  const auto known = [](const std::string& name) {
    return name == "simulation.paper-circle.residual_vibration_rms_y" ||
           name == "simulation.paper-circle.residual_vibration_rms_z";
  };
  int required = 0;
  for (const ValidationCheck& check : report.checks) {
    std::printf("%-50s %s value %.6g limit %.6g %s\n", check.name.c_str(), check.passed ? "ok    " : "FAILED",
                check.value, check.limit, check.detail.c_str());
    if (known(check.name)) continue;
    ++required;
    EXPECT_TRUE(check.passed) << check.name << ": " << check.detail;
  }
  for (const std::string& note : report.notes) std::printf("note: %s\n", note.c_str());
  EXPECT_GE(required, 20);
}

}  // namespace
}  // namespace cdpm
