// cdpm-design modes, run as a process (docs/modes-command.md).
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli/run_cdpm_design.h"

namespace {

using ToolRun = cdpm::testing::CommandRun;
using cdpm::testing::RunCdpmDesign;

ToolRun RunTool(const std::string& arguments) { return RunCdpmDesign(arguments); }

TEST(ModesCommand, JsonHasTheDocumentedKeys) {
  const ToolRun run = RunTool("modes --json");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  EXPECT_EQ(j.at("ee_equilibrium").size(), 3u);
  EXPECT_EQ(j.at("lengths").size(), 4u);
  EXPECT_EQ(j.at("tensions_ee_end").size(), 4u);
  EXPECT_EQ(j.at("tensions_anchor_end").size(), 4u);
  const auto& f = j.at("frequencies_hz");
  ASSERT_EQ(f.size(), 51u);  // 3·(4·4 + 1) dofs of the paper case
  EXPECT_EQ(j.at("ee_participation").size(), f.size());
  for (std::size_t k = 1; k < f.size(); ++k) EXPECT_LE(f[k - 1].get<double>(), f[k].get<double>());
  // Massless IK (the default) at (0, 0, 0): the EE sits ~13 mm above (model.md §3).
  EXPECT_NEAR(j["ee_equilibrium"][2].get<double>(), 0.0129, 0.001);
}

TEST(ModesCommand, SagIkPutsTheEeAtThePoint) {
  const ToolRun run = RunTool("modes --json --ik sag --at=3.1,-2.4,0.7 --elements 8 --mass consistent");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  EXPECT_NEAR(j["ee_equilibrium"][0].get<double>(), 3.1, 1e-9);
  EXPECT_NEAR(j["ee_equilibrium"][1].get<double>(), -2.4, 1e-9);
  EXPECT_NEAR(j["ee_equilibrium"][2].get<double>(), 0.7, 1e-9);
  EXPECT_EQ(j["frequencies_hz"].size(), 3u * (4 * 7 + 1));
  EXPECT_EQ(j["mass_model"], "consistent");
}

TEST(ModesCommand, TableIsReadable) {
  const ToolRun run = RunTool("modes");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("tension EE end [N]"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("frequency [Hz]"), std::string::npos) << run.out;
}

TEST(ModesCommand, BadInputsExitNonZeroWithOneLine) {
  const std::string bad_robot = std::string(CDPM_BINARY_DIR) + "/tests/modes_command_test_bad_robot." +
                                std::to_string(getpid()) + ".json";
  std::ofstream(bad_robot) << R"({"format": "cdpm-robot", "version": 1, "anchors": [[0,0,1],[1,0,1]]})";
  struct Case { std::string args, expected; };
  for (const Case& c : {Case{"modes --robot " + bad_robot, "anchors"},
                        Case{"modes --robot /nonexistent/robot.json", "cannot open"},
                        Case{"modes --at 0,0,12", "p = (0, 0, 12) m is unreachable"},
                        Case{"modes --at 1,2", "--at"},
                        Case{"modes --ik exact", "--ik"},
                        Case{"modes --elements 0", "--elements"}}) {
    const ToolRun run = RunTool(c.args);
    EXPECT_NE(run.exit_code, 0) << c.args;
    EXPECT_NE(run.err.find(c.expected), std::string::npos) << c.args << ": " << run.err;
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << c.args << ": " << run.err;
  }
  std::remove(bad_robot.c_str());
}

TEST(ModesCommand, HelpExitsZero) {
  const ToolRun run = RunTool("modes --help");
  EXPECT_EQ(run.exit_code, 0);
  EXPECT_NE(run.out.find("--ik"), std::string::npos);
}

}  // namespace
