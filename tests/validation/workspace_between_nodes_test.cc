// The workspace synthesis' between-node pass (design/pipeline/src/workspace_repair.h) on the paper
// case's default region (docs/synthesize-command.md, "Between the nodes"):
//  - with the anchor-tension sensor set, the sweep alone leaves points between the nodes below
//    ζ 0.6 (measured before the pass: 0.562 at the face centre (2, 1, 1) m); after the pass the
//    design meets every target, and the validation, from the file and at its own points (cell and
//    face centres, 200 random points, fresh sag IK), finds it strictly stable with ζ ≥ 0.6
//    everywhere and ≥ 0.7 at the nodes;
//  - the tension-only design, which already passes everywhere, is left bit for bit as it was: the
//    stored schedules/paper-workspace.json.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "cdpm/design/workspace_synthesis.h"
#include "cdpm/design/workspace_validation.h"
#include "cdpm/runtime/workspace_schedule.h"

namespace cdpm {
namespace {

WorkspaceDesignOptions DefaultRegion(const SensorSet& sensors) {
  WorkspaceDesignOptions options;
  SetPaperWorkspaceDefault(&options);
  options.design.threads = 2;
  options.design.date = "2026-12-12T09:52:59Z";  // the stored file's (`make schedules`)
  options.design.synthesis.sensors = sensors;
  return options;
}

const ValidationCheck& Check(const WorkspaceValidationReport& report, const std::string& name) {
  for (const ValidationCheck& check : report.checks) {
    if (check.name == name) return check;
  }
  ADD_FAILURE() << "no check " << name;
  return report.checks.front();
}

TEST(WorkspaceBetweenNodes, AnchorTensionDefaultRegionMeetsTheTargetsBetweenTheNodes) {
  SensorSet sensors;
  sensors.anchor_tension = true;
  const WorkspaceDesign design = DesignWorkspaceSchedule(PaperRobot(), DefaultRegion(sensors));
  ASSERT_TRUE(design.ok()) << design.failures.front();
  const WorkspaceBetweenNodes& between = design.between_nodes;
  std::printf("between the nodes: %d points, %d failing after the sweep, %d re-solved, %d kept, %d failing; "
              "min zeta %.4f at (%g, %g, %g) m\n",
              between.points, between.failing_before, between.resolves, between.accepted, between.failing,
              between.min_ee_damping, between.worst_at.x(), between.worst_at.y(), between.worst_at.z());
  EXPECT_EQ(between.points, 405);  // 207 edge midpoints, 158 face centres, 40 cell centres
  EXPECT_GT(between.failing_before, 0) << "the sweep alone no longer fails here: this test shows nothing";
  EXPECT_GT(between.accepted, 0);
  EXPECT_EQ(between.failing, 0) << between.first_failing;
  EXPECT_GE(between.min_ee_damping, 0.6);

  // The validation, from the written text, at its own points.
  const WorkspaceSchedule schedule =
      ParseWorkspaceSchedule(WorkspaceScheduleToJson(WorkspaceSchedule::FromData(design.schedule)));
  ASSERT_TRUE(schedule.data().sensors.anchor_tension);
  WorkspaceValidationOptions options;
  options.threads = 2;
  options.simulate = false;  // the closed loop is what the pass changes; the runs are 6 s more
  const WorkspaceValidationReport report = ValidateWorkspaceSchedule(schedule, options);
  for (const ValidationCheck& check : report.checks) {
    std::printf("%-45s %s %.6g (limit %.6g) %s\n", check.name.c_str(), check.passed ? "ok" : "FAILED", check.value,
                check.limit, check.detail.c_str());
    EXPECT_TRUE(check.passed) << check.name << ": " << check.detail;
  }
  EXPECT_GE(Check(report, "workspace.min_ee_damping").value, 0.6);
  EXPECT_GE(Check(report, "workspace.min_ee_damping_at_nodes").value, 0.7);
  EXPECT_GE(Check(report, "workspace.min_ee_decay").value, 0.5);
  EXPECT_LT(Check(report, "workspace.spectral_abscissa").value, 0.0);
}

TEST(WorkspaceBetweenNodes, APassingDesignIsLeftAsItWasTheStoredFile) {
  const WorkspaceDesign design = DesignWorkspaceSchedule(PaperRobot(), DefaultRegion(SensorSet{}));
  ASSERT_TRUE(design.ok()) << design.failures.front();
  EXPECT_EQ(design.between_nodes.failing_before, 0);
  EXPECT_EQ(design.between_nodes.resolves, 0);
  EXPECT_GE(design.between_nodes.min_ee_damping, 0.6);
  std::ifstream stored(std::string(CDPM_SOURCE_DIR) + "/schedules/paper-workspace.json");
  std::stringstream text;
  text << stored.rdbuf();
  EXPECT_EQ(WorkspaceScheduleToJson(WorkspaceSchedule::FromData(design.schedule)), text.str())
      << "schedules/paper-workspace.json no longer regenerates: `make schedules`";
}

}  // namespace
}  // namespace cdpm
