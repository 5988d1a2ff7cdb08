// cdpm-design limits, run as a process (docs/limits-command.md).
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>
#include <algorithm>

#include "cli/run_cdpm_design.h"

namespace {

using cdpm::testing::CommandRun;
using cdpm::testing::RunCdpmDesign;

const std::string kSchedule = std::string(CDPM_SOURCE_DIR) + "/schedules/paper-circle-max-damping.json";

// The stored paper schedule at the circle's start: every mode below 10 Hz of the paper case (the 32
// cable modes from 1.0 Hz and the three EE modes at 4.7, 7.2 and 9.5 Hz), the schedule's column
// filled, the per-mode LQR at least as damped as the open loop, and the vibration reference solved.
TEST(LimitsCommand, ScheduleAtTheCircleStart) {
  const CommandRun run = RunCdpmDesign("limits --schedule " + kSchedule + " --s 0 --json");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  EXPECT_TRUE(j.at("with_schedule").get<bool>());
  const auto& modes = j.at("modes");
  ASSERT_EQ(modes.size(), 35u);
  int ee_modes = 0;
  for (const auto& m : modes) {
    ASSERT_TRUE(m.contains("scheduled_damping"));
    ASSERT_EQ(m.at("observability").size(), 3u);
    const double f = m.at("frequency_hz").get<double>();
    EXPECT_GT(f, 1.0);
    EXPECT_LT(f, 10.0);
    // β = 1e-5 s assumed by the design: ζ = β ω / 2.
    EXPECT_NEAR(m.at("open_loop_damping").get<double>(), 1e-5 * M_PI * f, 1e-12);
    if (!m.at("lqr_best_damping").is_null()) {
      EXPECT_GT(m.at("lqr_best_damping").get<double>(), m.at("open_loop_damping").get<double>());
      EXPECT_LE(m.at("lqr_best_effort").get<double>(), 1.0);
    }
    if (m.at("is_ee_mode").get<bool>()) {
      ++ee_modes;
      EXPECT_GT(m.at("controllability").get<double>(), 0.1);
    }
  }
  EXPECT_EQ(ee_modes, 3);
  EXPECT_EQ(j.at("structural_damping").at("beta").get<double>(), 1e-5);
  EXPECT_EQ(j.at("vibration_lqr").at("status"), "solved");
  EXPECT_GT(j.at("vibration_lqr").at("h2_cost").get<double>(), 0.0);
  EXPECT_LT(j.at("vibration_lqr").at("closed_loop_abscissa").get<double>(), 0.0);
}

TEST(LimitsCommand, PointWithoutScheduleHasNoScheduleColumn) {
  const CommandRun run = RunCdpmDesign("limits --at=1,0,0 --max-frequency 5 --json");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  EXPECT_FALSE(j.at("with_schedule").get<bool>());
  ASSERT_EQ(j.at("modes").size(), 33u);  // the cable modes and the first EE mode (4.66 Hz)
  EXPECT_FALSE(j["modes"][0].contains("scheduled_damping"));
  const CommandRun table = RunCdpmDesign("limits --at=1,0,0 --max-frequency 5");
  ASSERT_EQ(table.exit_code, 0) << table.err;
  EXPECT_NE(table.out.find("zeta LQR best"), std::string::npos) << table.out;
  EXPECT_EQ(table.out.find("zeta sched"), std::string::npos) << table.out;
  EXPECT_NE(table.out.find("assuming beta = 1e-5 s"), std::string::npos) << table.out;
}

TEST(LimitsCommand, BadInputsExitNonZeroWithOneLine) {
  for (const std::string& args : std::vector<std::string>{"limits --max-frequency 0", "limits --schedule " + kSchedule + " --robot x.json",
                                 "limits --schedule /nonexistent.json", "limits --at 1,2"}) {
    const CommandRun run = RunCdpmDesign(args);
    EXPECT_EQ(run.exit_code, 1) << args;
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << args << ": " << run.err;
    EXPECT_NE(run.err.find("cdpm-design limits: error:"), std::string::npos) << run.err;
  }
}

}  // namespace
