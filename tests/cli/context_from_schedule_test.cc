// simulate, validate and report take the trajectory and IK from the schedule's design record
// (docs/simulate-command.md, "Context from the schedule"): a schedule designed along the example
// line is simulated along the line without --trajectory (an error of millimetres, not the metres
// of the paper circle), and a --trajectory that contradicts the record is refused in one line
// naming both.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "cli/run_cdpm_design.h"

namespace {

using cdpm::testing::CommandRun;
using cdpm::testing::RunCdpmDesign;

const std::string kSource = CDPM_SOURCE_DIR;
const std::string kLine = kSource + "/examples/trajectories/line.json";
const std::string kCircle = kSource + "/examples/trajectories/paper-circle.json";
const std::string kScratch =
    std::string(CDPM_BINARY_DIR) + "/tests/context_from_schedule_test." + std::to_string(getpid());

// A schedule designed along the line (8 samples: ~10 s), once for the whole test program.
const std::string& LineSchedule() {
  static const std::string path = [] {
    const std::string out = kScratch + ".line-schedule.json";
    const CommandRun run = RunCdpmDesign("synthesize --trajectory " + kLine + " --samples 8 --threads 2 --out " + out);
    EXPECT_EQ(run.exit_code, 0) << run.err;
    return out;
  }();
  return path;
}

double MaxOf(const nlohmann::json& v) {
  return std::max({v[0].get<double>(), v[1].get<double>(), v[2].get<double>()});
}

int Lines(const std::string& text) { return static_cast<int>(std::count(text.begin(), text.end(), '\n')); }

TEST(ContextFromSchedule, SimulateWithoutTrajectoryFollowsTheRecordedOne) {
  const CommandRun run = RunCdpmDesign("simulate --controller schedule --schedule " + LineSchedule() +
                                       " --duration 4 --json --out " + kScratch + ".sim-default");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const auto summary = nlohmann::json::parse(run.out);
  // Along the paper circle instead, the EE would be metres from the desired path (the line
  // starts at (-2, -1.5, 0), the circle at (1, 0, 0)); the vibration is a few millimetres.
  EXPECT_LT(MaxOf(summary["ee_error_max_mm"]), 50.0) << run.out;
  EXPECT_NE(run.err.find("diagonal-line, 8 s (the schedule's design.trajectory)"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("IK: sag (the schedule's design.ik)"), std::string::npos) << run.err;
}

TEST(ContextFromSchedule, SimulateAcceptsTheRecordedTrajectoryGivenAgain) {
  const CommandRun run = RunCdpmDesign("simulate --controller schedule --schedule " + LineSchedule() +
                                       " --trajectory " + kLine + " --duration 1 --json --out " + kScratch +
                                       ".sim-same");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_LT(MaxOf(nlohmann::json::parse(run.out)["ee_error_max_mm"]), 50.0);
}

TEST(ContextFromSchedule, SimulateRefusesAContradictingTrajectoryNamingBoth) {
  const CommandRun run = RunCdpmDesign("simulate --controller schedule --schedule " + LineSchedule() +
                                       " --trajectory " + kCircle + " --duration 1 --out " + kScratch +
                                       ".sim-contradicting");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_EQ(Lines(run.err), 1) << run.err;
  EXPECT_NE(run.err.find("--trajectory " + kCircle + " (paper-circle, 10 s periodic) contradicts the schedule's "
                         "design.trajectory (diagonal-line, 8 s); omit --trajectory to use the schedule's"),
            std::string::npos)
      << run.err;
  EXPECT_TRUE(run.out.empty());
}

// A file without a design record keeps the old defaults (the paper circle, sag) and says so.
TEST(ContextFromSchedule, SimulateWithoutARecordAssumesThePaperCircleAndSaysSo) {
  std::ifstream in(kSource + "/schedules/paper-circle.json");
  nlohmann::json schedule = nlohmann::json::parse(in);
  ASSERT_TRUE(schedule.contains("design"));
  schedule.erase("design");
  const std::string legacy = kScratch + ".legacy.json";
  std::ofstream(legacy) << schedule.dump(2);
  const CommandRun run = RunCdpmDesign("simulate --controller schedule --schedule " + legacy +
                                       " --duration 1 --json --out " + kScratch + ".sim-legacy");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find("no design record; assuming the paper circle (paper-circle, 10 s periodic)"),
            std::string::npos)
      << run.err;
  EXPECT_NE(run.err.find("no design record; assuming sag"), std::string::npos) << run.err;
}

}  // namespace

namespace {

// The report studies the paper circle: a schedule recorded along another trajectory is refused
// (before any of the study runs), naming both.
TEST(ContextFromSchedule, ReportRefusesAScheduleDesignedAlongAnotherTrajectory) {
  const CommandRun run = RunCdpmDesign("report --schedule " + LineSchedule() + " --out " + kScratch + ".report");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("design.trajectory (diagonal-line, 8 s), which contradicts the report's trajectory "
                         "(paper-circle, 10 s periodic)"),
            std::string::npos)
      << run.err;
}

}  // namespace

namespace {

TEST(ContextFromSchedule, ValidateRefusesAContradictingTrajectoryNamingBoth) {
  const CommandRun run =
      RunCdpmDesign("validate --schedule " + LineSchedule() + " --trajectory " + kCircle + " --no-robustness");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_EQ(Lines(run.err), 1) << run.err;
  EXPECT_NE(run.err.find("validate: --trajectory " + kCircle + " (paper-circle, 10 s periodic) contradicts the "
                         "schedule's design.trajectory (diagonal-line, 8 s)"),
            std::string::npos)
      << run.err;
  EXPECT_TRUE(run.out.empty()) << run.out;
}

// Without a record, a given trajectory replaces the reconstructed one (and the note says so).
TEST(ContextFromSchedule, ValidateTakesAGivenTrajectoryForAScheduleWithoutARecord) {
  std::ifstream in(LineSchedule());
  nlohmann::json schedule = nlohmann::json::parse(in);
  schedule.erase("design");
  const std::string legacy = kScratch + ".legacy-line.json";
  std::ofstream(legacy) << schedule.dump(2);
  const CommandRun run = RunCdpmDesign("validate --schedule " + legacy + " --trajectory " + kLine +
                                       " --no-robustness --no-simulation");
  EXPECT_NE(run.out.find("trajectory: diagonal-line (given)"), std::string::npos) << run.out << run.err;
  // Along the line the recorded lengths are the recomputed ones at the samples.
  EXPECT_NE(run.out.find("nominal.lengths_at_samples"), std::string::npos);
  const auto row = run.out.substr(run.out.find("nominal.lengths_at_samples"));
  EXPECT_NE(row.substr(0, row.find('\n')).find("PASS"), std::string::npos) << row;
}

}  // namespace
