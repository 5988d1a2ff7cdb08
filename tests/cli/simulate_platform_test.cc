// cdpm-design simulate on a rigid-platform robot (docs/simulate-command.md, "Rigid platforms"),
// run as a process: the orientation errors in the table, summary.json and timeseries.csv, and the
// options a platform does not support refused in one line.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "cli/run_cdpm_design.h"

namespace {

using cdpm::testing::ReadWhole;
using cdpm::testing::RunCdpmDesign;

const std::string kRobot = std::string(CDPM_SOURCE_DIR) + "/examples/robots/cogiro.json";
const std::string kTour = std::string(CDPM_SOURCE_DIR) + "/examples/trajectories/cogiro-tour.json";

TEST(SimulatePlatform, WritesPositionAndOrientationErrors) {
  const std::string out = ::testing::TempDir() + "/cdpm-simulate-platform";
  const auto run = RunCdpmDesign("simulate --json --robot " + kRobot + " --trajectory " + kTour +
                                 " --duration 1 --elements 3 --out " + out);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  EXPECT_EQ(j.at("status"), "completed");
  for (const char* key : {"ee_error_max_mm", "ee_orientation_error_max_mrad", "ee_orientation_error_mean_mrad",
                          "ee_orientation_error_rms_mrad"}) {
    ASSERT_EQ(j.at(key).size(), 3u) << key;
  }
  EXPECT_GT(j["ee_orientation_error_max_mrad"][2].get<double>(), 0.0);
  EXPECT_NE(run.err.find("orientation error max"), std::string::npos) << run.err;  // the table
  EXPECT_EQ(nlohmann::json::parse(ReadWhole(out + "/summary.json")).at("ee_orientation_error_rms_mrad"),
            j.at("ee_orientation_error_rms_mrad"));
  const std::string csv = ReadWhole(out + "/timeseries.csv");
  const std::string header = csv.substr(0, csv.find('\n'));
  EXPECT_NE(header.find(",ee_rotation_x_mrad,ee_rotation_y_mrad,ee_rotation_z_mrad,ee_orientation_error_x_mrad,"
                        "ee_orientation_error_y_mrad,ee_orientation_error_z_mrad"),
            std::string::npos)
      << header;
}

TEST(SimulatePlatform, UnsupportedOptionsAreOneLineErrors) {
  const std::string base = "simulate --robot " + kRobot + " --trajectory " + kTour +
                           " --duration 0.1 --elements 2 --out " + ::testing::TempDir() + "/cdpm-simulate-refused";
  const std::pair<std::string, std::string> cases[] = {
      {" --integrator rk4", "simulation.integrator = rk4: a rigid platform is simulated by generalized-alpha only"},
      {" --controller paper", "--controller paper is for point-mass robots"},
  };
  for (const auto& [flag, message] : cases) {
    const auto run = RunCdpmDesign(base + flag);
    EXPECT_EQ(run.exit_code, 1) << flag;
    EXPECT_NE(run.err.find(message), std::string::npos) << flag << ": " << run.err;
    EXPECT_EQ(run.err.find('\n'), run.err.size() - 1) << flag << ": one line: " << run.err;
  }
}

}  // namespace
