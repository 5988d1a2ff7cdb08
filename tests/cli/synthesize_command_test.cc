// cdpm-design synthesize, run as a process (docs/synthesize-command.md): the JSON summary, the
// schedule written atomically, and a failing design exiting non-zero without writing anything.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cdpm/runtime/gain_schedule.h"
#include "cli/run_cdpm_design.h"

namespace {

const std::string kScratch = std::string(CDPM_BINARY_DIR) + "/tests/synthesize_command_test." +
                             std::to_string(getpid());

using cdpm::testing::CommandRun;

CommandRun Synthesize(const std::string& arguments) {
  return cdpm::testing::RunCdpmDesign("synthesize " + arguments);
}

bool Exists(const std::string& path) { return std::ifstream(path).good(); }

// Three samples, no tie-break run: a few seconds.
const std::string kQuick = " --samples 3 --tie-tolerance 0 --threads 2";

TEST(SynthesizeCommand, WritesTheScheduleAndAJsonSummary) {
  const std::string out = kScratch + ".schedule.json";
  const CommandRun run = Synthesize("--out " + out + kQuick + " --json");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json summary = nlohmann::json::parse(run.out);  // stdout is one object
  ASSERT_EQ(summary.at("samples").size(), 3u);
  for (const auto& s : summary.at("samples")) {
    for (const char* key : {"s", "min_ee_damping", "min_ee_decay", "spectral_abscissa", "gain_norm"}) {
      EXPECT_TRUE(s.at(key).is_number()) << key;
    }
    EXPECT_LT(s.at("spectral_abscissa").get<double>(), 0.0);
  }
  EXPECT_EQ(summary.at("solver"), "nlopt");  // SynthesisOptions' default
  EXPECT_EQ(summary.at("goal"), "min-vibration");  // the default along a trajectory
  EXPECT_GT(summary.at("wall_time_s").get<double>(), 0.0);
  EXPECT_NE(run.err.find("note: structural damping"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("min EE z"), std::string::npos) << "the table goes to stderr with --json";
  const cdpm::GainSchedule schedule = cdpm::LoadGainSchedule(out);
  EXPECT_EQ(schedule.num_samples(), 3);
  EXPECT_EQ(schedule.data().samples[1].min_ee_damping,
            summary.at("samples")[1].at("min_ee_damping").get<double>());
  EXPECT_FALSE(Exists(out + ".tmp." + std::to_string(getpid())));
  std::remove(out.c_str());
}

TEST(SynthesizeCommand, FailingSamplesExitNonZeroAndWriteNothing) {
  const std::string out = kScratch + ".failed.json";
  // The targets as set: without --reach-margin none is lowered, and the error suggests the option.
  const std::string unreachable = " --goal min-effort --gain-bound 0.001 --max-iterations 30";
  const CommandRun run = Synthesize("--out " + out + kQuick + unreachable);
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("--reach-margin 0.5 lowers it"), std::string::npos) << run.err;
  // The backend names the outcome (Ipopt: infeasible, NLopt SLSQP: failed); the line names the
  // sample and the unmet target.
  EXPECT_NE(run.err.find("failed: sample 0 (t = 0 s): synthesis "), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("< damping_target 0.7"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("not written"), std::string::npos) << run.err;
  EXPECT_FALSE(Exists(out));
  // Asked for, the cap lowers the targets to half of what the tiny gains reach, says so, and the
  // design then meets them (docs/synthesis.md, "Targets the winches can reach").
  const CommandRun capped = Synthesize("--out " + out + kQuick + unreachable + " --reach-margin 0.5");
  EXPECT_EQ(capped.exit_code, 0) << capped.err;
  EXPECT_NE(capped.err.find("capped at the winches' reach"), std::string::npos) << capped.err;
  std::remove(out.c_str());
}

TEST(SynthesizeCommand, LeakBoundsReachTheSynthesis) {
  // --leak-min = --leak-max fixes K_L (synthesis.leak_min/leak_max, docs/synthesis.md).
  const std::string out = kScratch + ".leak.json";
  const CommandRun run = Synthesize("--out " + out + kQuick + " --solver nlopt --leak-min 2.5 --leak-max 2.5");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const cdpm::GainSchedule schedule = cdpm::LoadGainSchedule(out);
  for (const cdpm::ScheduleSample& sample : schedule.data().samples) {
    for (int i = 0; i < sample.K_L.size(); ++i) EXPECT_EQ(sample.K_L[i], 2.5);
  }
  std::remove(out.c_str());
  const CommandRun bad = Synthesize("--out " + out + kQuick + " --leak-min 3 --leak-max 1");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("--leak-max 1: must be >= --leak-min 3"), std::string::npos) << bad.err;
  EXPECT_FALSE(Exists(out));
}

TEST(SynthesizeCommand, BadInputIsOneLineNamingIt) {
  CommandRun run = Synthesize(kQuick);
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("--out: required"), std::string::npos) << run.err;
  run = Synthesize("--out x.json --samples 1");
  EXPECT_NE(run.exit_code, 0);
  EXPECT_NE(run.err.find("--samples"), std::string::npos) << run.err;
  run = Synthesize("--out x.json --trajectory /nonexistent/t.json");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("/nonexistent/t.json: cannot open"), std::string::npos) << run.err;
}

TEST(SynthesizeCommand, SensorSetsReachTheSchedule) {
  // The anchor load cells: the schedule records the set and carries their blocks
  // (docs/schedule-format.md, "Sensors"), stable at every sample. The EE velocity does not design
  // on the circle yet (unstable between samples: docs/synthesis.md, "Sensor sets", known defects);
  // its blocks are tested on the runtime side (tests/runtime/sensor_schedule_test.cc).
  const std::string out = kScratch + ".sensors.json";
  const CommandRun run =
      Synthesize("--out " + out + kQuick + " --sensors ee-tension,anchor-tension --json");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const cdpm::GainSchedule schedule = cdpm::LoadGainSchedule(out);
  EXPECT_TRUE(schedule.sensors().anchor_tension && !schedule.sensors().ee_velocity);
  for (const cdpm::ScheduleSample& x : schedule.data().samples) {
    EXPECT_EQ(x.K_A.rows(), 4);
    EXPECT_EQ(x.K_V.size(), 0);
    EXPECT_LT(x.spectral_abscissa, 0.0);
    // T_a,ref differs from T_ref (the cable's weight).
    EXPECT_GT((x.anchor_tensions_ref - x.tensions_ref).cwiseAbs().minCoeff(), 0.1);
  }
  std::remove(out.c_str());
  CommandRun bad = Synthesize("--out x.json --sensors ee-tension,imu");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("synthesize: --sensors = \"ee-tension,imu\": unknown sensor \"imu\""), std::string::npos)
      << bad.err;
  bad = Synthesize("--out x.json --baseline --sensors ee-tension,ee-velocity");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("the baseline feeds back the EE-end tensions alone"), std::string::npos) << bad.err;
}

}  // namespace
