// The goal of `synthesize` without --goal (docs/synthesize-command.md, "The default goal"): the
// command run as `make schedules` runs it writes the two stored paper-circle schedules byte for
// byte, the default (min-vibration) and `--goal max-damping` (the earlier default).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string>

#include "cli/run_cdpm_design.h"

namespace {

const std::string kSource = CDPM_SOURCE_DIR;
const std::string kScratch =
    std::string(CDPM_BINARY_DIR) + "/tests/default_goal_test." + std::to_string(getpid());

// `synthesize [goal] --out F` with the stored files' date; the file written, or "" on failure.
std::string Designed(const std::string& goal, const std::string& out) {
  ::setenv("SOURCE_DATE_EPOCH", "1797069179", 1);  // 2026-12-12T09:52:59Z, the stored files' date
  const cdpm::testing::CommandRun run = cdpm::testing::RunCdpmDesign("synthesize " + goal + " --out " + out);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  const std::string text = cdpm::testing::ReadWhole(out);
  std::remove(out.c_str());
  return text;
}

std::string GoalOf(const std::string& schedule_text) {
  return nlohmann::json::parse(schedule_text).at("provenance").at("goal").get<std::string>();
}

TEST(DefaultGoal, PaperCircleWithoutGoalIsTheStoredMinVibrationSchedule) {
  const std::string stored = cdpm::testing::ReadWhole(kSource + "/schedules/paper-circle.json");
  ASSERT_FALSE(stored.empty()) << "schedules/paper-circle.json is missing: `make schedules`";
  EXPECT_EQ(GoalOf(stored), "min-vibration");
  const std::string designed = Designed("", kScratch + ".default.json");
  EXPECT_TRUE(designed == stored) << "the default design changed: regenerate with `make schedules`";
}

TEST(DefaultGoal, MaxDampingGoalIsTheStoredMaxDampingSchedule) {
  const std::string stored = cdpm::testing::ReadWhole(kSource + "/schedules/paper-circle-max-damping.json");
  ASSERT_FALSE(stored.empty()) << "schedules/paper-circle-max-damping.json is missing: `make schedules`";
  EXPECT_EQ(GoalOf(stored), "max-damping");
  const std::string designed = Designed("--goal max-damping", kScratch + ".max-damping.json");
  EXPECT_TRUE(designed == stored) << "the max-damping design changed: regenerate with `make schedules`";
}

}  // namespace
