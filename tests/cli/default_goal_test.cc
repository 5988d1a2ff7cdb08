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

// The stored file `name` has provenance goal `goal` and is what `synthesize ARGS --out F` writes.
void ExpectRegenerated(const std::string& name, const std::string& args, const std::string& goal) {
  const std::string stored = cdpm::testing::ReadWhole(kSource + "/schedules/" + name);
  ASSERT_FALSE(stored.empty()) << "schedules/" << name << " is missing: `make schedules`";
  EXPECT_EQ(GoalOf(stored), goal);
  const std::string designed = Designed(args, kScratch + "." + goal + ".json");
  EXPECT_TRUE(designed == stored) << "synthesize " << args << " designs another " << name
                                  << " now: regenerate with `make schedules`";
}

TEST(DefaultGoal, PaperCircleWithoutGoalIsTheStoredMinVibrationSchedule) {
  ExpectRegenerated("paper-circle.json", "", "min-vibration");
}

TEST(DefaultGoal, MaxDampingGoalIsTheStoredMaxDampingSchedule) {
  ExpectRegenerated("paper-circle-max-damping.json", "--goal max-damping", "max-damping");
}

}  // namespace
