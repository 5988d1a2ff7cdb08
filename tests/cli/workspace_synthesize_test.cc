// cdpm-design synthesize --region and eval --at, run as processes (docs/synthesize-command.md,
// "Workspace schedules"): a tiny grid end to end (robot with 2 elements per cable, a few
// seconds), the summary, the file loading in the runtime, eval at a point and outside the box,
// and a failing design writing nothing.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cdpm/runtime/robot_description.h"
#include "cdpm/runtime/workspace_schedule.h"
#include "cli/run_cdpm_design.h"
#include "cli/small_robot.h"

namespace {

const std::string kScratch = std::string(CDPM_BINARY_DIR) + "/tests/workspace_synthesize_test." +
                             std::to_string(getpid());

std::string SmallRobotFile() { return cdpm::testing::WriteSmallPaperRobot(kScratch + ".robot.json"); }

TEST(WorkspaceSynthesizeCommand, TinyRegionEndToEnd) {
  const std::string robot = SmallRobotFile(), out = kScratch + ".workspace.json";
  const cdpm::testing::CommandRun run = cdpm::testing::RunCdpmDesign(
      "synthesize --robot " + robot + " --region -1,1,-1,1,-0.5,0 --grid 2,2,2 --threads 2 --json --out " + out);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json summary = nlohmann::json::parse(run.out);
  EXPECT_EQ(summary.at("nodes"), 8);
  EXPECT_EQ(summary.at("feasible"), 8);
  EXPECT_TRUE(summary.at("ok").get<bool>());
  EXPECT_LT(summary.at("spectral_abscissa").get<double>(), 0.0);
  EXPECT_NE(run.err.find("ETA"), std::string::npos) << run.err;
  const cdpm::WorkspaceSchedule schedule = cdpm::LoadWorkspaceSchedule(out);
  EXPECT_EQ(schedule.num_nodes(), 8);
  // Without --goal a workspace schedule keeps max-damping (docs/synthesize-command.md, "The default goal").
  ASSERT_TRUE(schedule.data().design.has_value());
  EXPECT_EQ(schedule.data().design->goal, "max-damping");
  EXPECT_EQ(schedule.box_min(), Eigen::Vector3d(-1, -1, -0.5));

  const cdpm::testing::CommandRun eval =
      cdpm::testing::RunCdpmDesign("eval --schedule " + out + " --at 0.2,-0.3,-0.1 --acc 0.5,0,0 --json");
  ASSERT_EQ(eval.exit_code, 0) << eval.err;
  const nlohmann::json e = nlohmann::json::parse(eval.out);
  EXPECT_FALSE(e.at("clamped").get<bool>());
  EXPECT_EQ(e.at("K_T").size(), 4u);
  EXPECT_EQ(e.at("lengths").size(), 4u);
  // L_nom = L₀ + L_a a: the acceleration moves the lengths.
  cdpm::WorkspaceEvaluation at_rest(schedule);
  cdpm::EvaluateWorkspace(schedule, Eigen::Vector3d(0.2, -0.3, -0.1), Eigen::Vector3d::Zero(), &at_rest);
  EXPECT_NE(e.at("lengths")[0].get<double>(), at_rest.lengths[0]);
  const cdpm::testing::CommandRun outside =
      cdpm::testing::RunCdpmDesign("eval --schedule " + out + " --at 5,0,0 --json");
  ASSERT_EQ(outside.exit_code, 0) << outside.err;
  EXPECT_TRUE(nlohmann::json::parse(outside.out).at("clamped").get<bool>());
  std::remove(out.c_str());
  std::remove(robot.c_str());
}

TEST(WorkspaceSynthesizeCommand, FailingNodesExitNonZeroAndWriteNothing) {
  const std::string robot = SmallRobotFile(), out = kScratch + ".failed.json";
  const cdpm::testing::CommandRun run = cdpm::testing::RunCdpmDesign(
      "synthesize --robot " + robot + " --region -1,1,-1,1,-0.5,0 --grid 2,2,2 --threads 2 --goal min-effort "
      "--gain-bound 0.001 --max-iterations 30 --out " + out);
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("failed: node 0 (0, 0, 0) at (-1, -1, -0.5) m: "), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("not written"), std::string::npos) << run.err;
  EXPECT_FALSE(std::ifstream(out).good());
  std::remove(robot.c_str());
}

TEST(WorkspaceSynthesizeCommand, BadRegionIsOneLine) {
  const cdpm::testing::CommandRun run =
      cdpm::testing::RunCdpmDesign("synthesize --region 1,-1,0,1,0,1 --grid 2,2,2 --out /tmp/never.json");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("--region: xmax"), std::string::npos) << run.err;
  EXPECT_EQ(run.err.find('\n'), run.err.size() - 1) << run.err;
}

// --workspace is the paper robot's default region: another robot is refused in one line, and a
// bad --nominal-grid is named.
TEST(WorkspaceSynthesizeCommand, DefaultRegionIsThePaperRobotsOnly) {
  const std::string robot = SmallRobotFile();
  const cdpm::testing::CommandRun other =
      cdpm::testing::RunCdpmDesign("synthesize --robot " + robot + " --workspace --out /tmp/never.json");
  EXPECT_EQ(other.exit_code, 1);
  EXPECT_NE(other.err.find("--workspace is the paper robot's default region"), std::string::npos) << other.err;
  EXPECT_EQ(other.err.find('\n'), other.err.size() - 1) << other.err;
  const cdpm::testing::CommandRun bad =
      cdpm::testing::RunCdpmDesign("synthesize --workspace --nominal-grid 21,1,9 --out /tmp/never.json");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("--nominal-grid 21,1,9: expected integers in [2, 1000]"), std::string::npos) << bad.err;
  std::remove(robot.c_str());
}

}  // namespace

namespace {

// --region without --grid: the gains at most 2 m apart, L₀ on a nominal grid at most 0.5 m apart
// (docs/synthesize-command.md): over 2 × 2 × 1.2 m that is 2 × 2 × 2 gain nodes and a 5 × 5 × 4
// nominal grid, the same file as with those grids given (date fixed).
TEST(WorkspaceSynthesizeCommand, RegionAloneTakesTheDefaultSpacings) {
  ::setenv("SOURCE_DATE_EPOCH", "1797069179", 1);
  const std::string robot = SmallRobotFile(), spaced = kScratch + ".spaced.json", given = kScratch + ".given.json";
  const std::string design = "synthesize --robot " + robot + " --region -1,1,-1,1,-0.7,0.5 --threads 2 ";
  const cdpm::testing::CommandRun a = cdpm::testing::RunCdpmDesign(design + "--out " + spaced);
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const nlohmann::json file = nlohmann::json::parse(cdpm::testing::ReadWhole(spaced));
  EXPECT_EQ(file.at("version"), 2);
  EXPECT_EQ(file.at("scheduling").at("axes").at("z"), nlohmann::json({-0.7, 0.5}));
  EXPECT_EQ(file.at("nominal_grid").at("axes").at("x"), nlohmann::json({-1.0, -0.5, 0.0, 0.5, 1.0}));
  EXPECT_EQ(file.at("nominal_grid").at("axes").at("z").size(), 4u);  // 1.2 m: 3 cells of 0.4 m
  const cdpm::testing::CommandRun b =
      cdpm::testing::RunCdpmDesign(design + "--grid 2,2,2 --nominal-grid 5,5,4 --out " + given);
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_TRUE(cdpm::testing::ReadWhole(spaced) == cdpm::testing::ReadWhole(given)) << "diff " << spaced << " " << given;
  for (const std::string& path : {robot, spaced, given}) std::remove(path.c_str());
}

// The workspace-only options without --region (or --workspace) are refused in one line, before
// any design starts.
TEST(WorkspaceSynthesizeCommand, GridWithoutRegionIsOneLine) {
  for (const std::string option : {"--grid 3,3,3", "--nominal-grid 5,5,5", "--no-warm-start", "--workspace-nominal linear"}) {
    const cdpm::testing::CommandRun run = cdpm::testing::RunCdpmDesign("synthesize " + option + " --out /tmp/never.json");
    EXPECT_EQ(run.exit_code, 1) << option;
    const std::string name = option.substr(0, option.find(' '));
    EXPECT_NE(run.err.find(name + " applies to a workspace schedule only: give --region"), std::string::npos) << run.err;
    EXPECT_EQ(run.err.find('\n'), run.err.size() - 1) << run.err;
  }
}

}  // namespace
