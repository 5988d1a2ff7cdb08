// cdpm-design validate with a workspace schedule, run as a process (docs/validate-command.md,
// "Workspace schedules"): a tiny schedule made here by synthesize --region (2 × 2 × 2 grid,
// 2 elements per cable) checked at its nodes, cell and face centres and a few random points and
// in the three nonlinear simulations; the same schedule with its gains zeroed fails.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cdpm/runtime/robot_description.h"
#include "cdpm/runtime/workspace_schedule.h"
#include "cli/run_cdpm_design.h"

namespace {

const std::string kScratch = std::string(CDPM_BINARY_DIR) + "/tests/workspace_validate_test." +
                             std::to_string(getpid());

class WorkspaceValidate : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    cdpm::RobotDescription robot = cdpm::PaperRobot();
    robot.elements_per_cable = 2;
    robot_ = kScratch + ".robot.json";
    std::ofstream(robot_) << cdpm::RobotToJson(robot);
    schedule_ = kScratch + ".workspace.json";
    // The paper circle (radius 1 m about the origin, z = 0) lies inside this region.
    const cdpm::testing::CommandRun run = cdpm::testing::RunCdpmDesign(
        "synthesize --robot " + robot_ + " --region -1.2,1.2,-1.2,1.2,-0.5,0 --grid 2,2,2 --threads 2 --out " + schedule_);
    ASSERT_EQ(run.exit_code, 0) << run.err;
  }
  static void TearDownTestSuite() {
    std::remove(robot_.c_str());
    std::remove(schedule_.c_str());
  }
  static std::string robot_, schedule_;
};
std::string WorkspaceValidate::robot_, WorkspaceValidate::schedule_;

const nlohmann::json* Find(const nlohmann::json& result, const std::string& name) {
  for (const auto& check : result.at("checks")) {
    if (check.at("name") == name) return &check;
  }
  return nullptr;
}

TEST_F(WorkspaceValidate, PointsAndSimulations) {
  const cdpm::testing::CommandRun run = cdpm::testing::RunCdpmDesign(
      "validate --schedule " + schedule_ + " --robot " + robot_ + " --points 6 --threads 2 --json");
  ASSERT_TRUE(run.exit_code == 0 || run.exit_code == 1) << run.err;
  const nlohmann::json result = nlohmann::json::parse(run.out);
  EXPECT_EQ(result.at("passed").get<bool>(), run.exit_code == 0);
  // 8 nodes, 1 cell centre, 6 face centres, 6 random points.
  bool counted = false;
  for (const auto& note : result.at("notes")) {
    counted = counted || note.get<std::string>().find("21 points (8 nodes, 1 cell centres, 6 face centres, 6 random") !=
                             std::string::npos;
  }
  EXPECT_TRUE(counted) << result.at("notes").dump();
  // Each of these must hold on this schedule (the design's targets at its own nodes, the fresh IK
  // reproducing the stored L0, stability between nodes, and every simulation).
  for (const char* name : {"fingerprint", "workspace.lengths_at_nodes", "workspace.spectral_abscissa",
                           "workspace.recorded_damping_reproduced", "workspace.recorded_abscissa_reproduced",
                           "simulation.paper-circle.completed", "simulation.paper-circle.slack_events",
                           "simulation.diagonal-line.completed", "simulation.diagonal-line.slack_events",
                           "simulation.random-spline.completed", "simulation.random-spline.slack_events"}) {
    const nlohmann::json* check = Find(result, name);
    ASSERT_NE(check, nullptr) << name << " missing: " << run.out;
    EXPECT_TRUE(check->at("passed").get<bool>()) << check->dump();
  }
  for (const char* name : {"workspace.lengths_interpolated", "workspace.min_ee_damping", "workspace.min_ee_decay",
                           "simulation.diagonal-line.residual_vibration_rms_x"}) {
    EXPECT_NE(Find(result, name), nullptr) << name;
  }
  // The interpolation error between nodes 2.4 m apart is measured, finite and not zero.
  const double length_error = Find(result, "workspace.lengths_interpolated")->at("value").get<double>();
  EXPECT_GT(length_error, 0.0);
  EXPECT_LT(length_error, 0.05);
}

TEST_F(WorkspaceValidate, ZeroGainsFailTheDampingCheck) {
  cdpm::WorkspaceScheduleData data = cdpm::LoadWorkspaceSchedule(schedule_).data();
  for (cdpm::WorkspaceNode& node : data.nodes) {
    if (node.feasible) node.K_T.setZero();
  }
  const std::string zeroed = kScratch + ".zeroed.json";
  cdpm::SaveWorkspaceSchedule(cdpm::WorkspaceSchedule::FromData(data), zeroed);
  const cdpm::testing::CommandRun run = cdpm::testing::RunCdpmDesign(
      "validate --schedule " + zeroed + " --robot " + robot_ + " --points 2 --threads 2 --no-simulation --json");
  EXPECT_EQ(run.exit_code, 1) << run.err;
  const nlohmann::json result = nlohmann::json::parse(run.out);
  EXPECT_FALSE(result.at("passed").get<bool>());
  const nlohmann::json* damping = Find(result, "workspace.min_ee_damping");
  ASSERT_NE(damping, nullptr);
  EXPECT_FALSE(damping->at("passed").get<bool>()) << damping->dump();
  EXPECT_NE(run.err.find("FAILED workspace.min_ee_damping"), std::string::npos) << run.err;
  std::remove(zeroed.c_str());
}

}  // namespace
