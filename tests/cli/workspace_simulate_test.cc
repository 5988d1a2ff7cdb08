// cdpm-design simulate --controller schedule with a workspace schedule, run as a process
// (docs/simulate-command.md, "Workspace schedules"): a tiny schedule made here by synthesize
// --region (2 × 2 × 2 grid, 2 elements per cable) drives a line inside its region, stable and
// without slack; a line that leaves the region is refused naming the first point and time.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cdpm/runtime/robot_description.h"
#include "cdpm/runtime/workspace_schedule.h"
#include "cli/run_cdpm_design.h"

namespace {

const std::string kScratch = std::string(CDPM_BINARY_DIR) + "/tests/workspace_simulate_test." +
                             std::to_string(getpid());

std::string LineFile(const std::string& name, const std::string& start, const std::string& end, double duration) {
  const std::string path = kScratch + "." + name + ".json";
  std::ofstream(path) << "{\"format\": \"cdpm-trajectory\", \"version\": 1, \"name\": \"" << name
                      << "\", \"type\": \"line\", \"start\": [" << start << "], \"end\": [" << end
                      << "], \"duration\": " << duration << "}";
  return path;
}

class WorkspaceSimulate : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    cdpm::RobotDescription robot = cdpm::PaperRobot();
    robot.elements_per_cable = 2;
    robot_ = kScratch + ".robot.json";
    std::ofstream(robot_) << cdpm::RobotToJson(robot);
    schedule_ = kScratch + ".workspace.json";
    const cdpm::testing::CommandRun run = cdpm::testing::RunCdpmDesign(
        "synthesize --robot " + robot_ + " --region -1,1,-1,1,-0.5,0 --grid 2,2,2 --threads 2 --out " + schedule_);
    ASSERT_EQ(run.exit_code, 0) << run.err;
  }
  static void TearDownTestSuite() {
    std::remove(robot_.c_str());
    std::remove(schedule_.c_str());
  }
  static std::string robot_, schedule_;
};
std::string WorkspaceSimulate::robot_, WorkspaceSimulate::schedule_;

TEST_F(WorkspaceSimulate, LineInsideTheRegionIsStableWithoutSlack) {
  // Diagonal through the box interior, quintic time law (ends at rest).
  const std::string line = LineFile("inside", "-0.8,-0.7,-0.4", "0.8,0.7,-0.1", 4.0);
  const std::string out = kScratch + ".out";
  const cdpm::testing::CommandRun run = cdpm::testing::RunCdpmDesign(
      "simulate --controller schedule --schedule " + schedule_ + " --trajectory " + line + " --json --out " + out);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json controlled = nlohmann::json::parse(run.out);
  EXPECT_EQ(controlled.at("status"), "completed");
  EXPECT_EQ(controlled.at("controller"), "schedule");
  EXPECT_EQ(controlled.at("ik"), "schedule");
  EXPECT_EQ(controlled.at("slack_events").get<int>(), 0);
  EXPECT_GT(controlled.at("min_tension_n").get<double>(), 100.0);
  EXPECT_GT(controlled.at("winch_command_peak").get<double>(), 0.0);
  // Bounded: on this 2 × 2 × 2 grid L₀ is trilinear and its error (centimetres in the middle of
  // the cell, docs/model.md §10) is EE tracking error, but the run does not drift away.
  for (int axis = 0; axis < 3; ++axis) EXPECT_LT(controlled.at("ee_error_max_mm")[axis].get<double>(), 200.0);
  // The machine's nominal lengths are the schedule's at p(t), p̈(t): at t = 2 s (the line's
  // midpoint, where the quintic law's acceleration is 0) the time series holds L_nom(p(2), 0).
  std::ifstream csv(out + "/timeseries.csv");
  std::string header, row;
  std::getline(csv, header);
  while (std::getline(csv, row) && row.rfind("2,", 0) != 0) {
  }
  ASSERT_EQ(row.rfind("2,", 0), 0u) << "no row at t = 2 s";
  std::vector<std::string> names, values;
  auto split = [](const std::string& line, std::vector<std::string>* cells) {
    std::stringstream in(line);
    for (std::string cell; std::getline(in, cell, ',');) cells->push_back(cell);
  };
  split(header, &names);
  split(row, &values);
  const cdpm::WorkspaceSchedule schedule = cdpm::LoadWorkspaceSchedule(schedule_);
  cdpm::WorkspaceEvaluation at(schedule);
  cdpm::EvaluateWorkspace(schedule, Eigen::Vector3d(0.0, 0.0, -0.25), Eigen::Vector3d::Zero(), &at);
  for (int i = 0; i < 4; ++i) {
    const auto column = std::find(names.begin(), names.end(), "length_nominal_m_" + std::to_string(i + 1));
    ASSERT_NE(column, names.end());
    EXPECT_NEAR(std::stod(values[column - names.begin()]), at.lengths[i], 1e-8 * at.lengths[i]) << "cable " << i;
  }
  std::filesystem::remove_all(out);
  std::remove(line.c_str());
}

TEST_F(WorkspaceSimulate, TrajectoryLeavingTheRegionIsRefusedNamingPointAndTime) {
  // x = 1 is left at τ = 1/2 of the quintic law (midpoint of 0 → 2), t = 1 s.
  const std::string line = LineFile("leaving", "0,0,-0.2", "2,0,-0.2", 2.0);
  const std::string out = kScratch + ".refused";
  const cdpm::testing::CommandRun run = cdpm::testing::RunCdpmDesign(
      "simulate --controller schedule --schedule " + schedule_ + " --trajectory " + line + " --out " + out);
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("leaves the workspace schedule's region [-1, 1] x [-1, 1] x [-0.5, 0] m: first at t = 1"),
            std::string::npos)
      << run.err;
  EXPECT_NE(run.err.find("p = (1.0"), std::string::npos) << run.err;
  EXPECT_FALSE(std::filesystem::exists(out + "/summary.json"));
  std::remove(line.c_str());
}

}  // namespace
