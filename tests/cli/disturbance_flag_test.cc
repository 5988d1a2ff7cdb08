// cdpm-design simulate --disturbance (docs/simulate-command.md, "Disturbances"): every malformed
// spec is one line on stderr naming the flag, the field and the rule (exit 1, nothing written);
// a disturbed run reports the vibration caused in summary.json, --json and timeseries.csv, and an
// undisturbed run's outputs have none of those keys.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "run_cdpm_design.h"

namespace cdpm {
namespace {

using cdpm::testing::CommandRun;
using cdpm::testing::ReadWhole;
using cdpm::testing::RunCdpmDesign;

std::string FirstLine(const std::string& text) { return text.substr(0, text.find('\n')); }

std::string FreshDirectory(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/disturbance_flag." + std::to_string(::getpid()) + "." + name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::string HoldFile(const std::string& dir, double duration) {
  const std::string path = dir + "/hold.json";
  std::ofstream(path) << R"({"format": "cdpm-trajectory", "version": 1, "type": "hold", "position": [0, 0, 0], "duration": )"
                      << duration << "}\n";
  return path;
}

struct BadSpec {
  std::string arguments, expected_first_line;
};

TEST(DisturbanceFlag, MalformedSpecsAreOneLineNamingTheFieldAndTheRule) {
  const std::string prefix = "cdpm-design simulate: error: simulate: --disturbance ";
  const std::vector<BadSpec> cases = {
      {"impulse:2,w,1", "impulse:2,w,1: axis 'w': must be x, y or z"},
      {"impulse:1e9,x,1", "impulse:1e9,x,1: J 1e+09: expected a number in [-10000, 10000] N*s"},
      {"impulse:abc,x,1", "impulse:abc,x,1: J 'abc': expected a number in [-10000, 10000] N*s"},
      {"impulse:nan,x,1", "impulse:nan,x,1: J 'nan': expected a number in [-10000, 10000] N*s"},
      {"impulse:2,x,-1", "impulse:2,x,-1: t0 -1: expected a number in [0, 3600] s"},
      {"impulse:2,x,1,0", "impulse:2,x,1,0: duration 0: expected a number in [1e-04, 10] s"},
      {"impulse:2,x", "impulse:2,x: impulse: expected J,axis,t0[,duration], got 2 fields"},
      {"impulse:2,x,,", "impulse:2,x,,: t0 (empty): expected a number in [0, 3600] s"},
      {"payload:4", "payload:4: payload: expected dm,t0, got 1 field"},
      {"payload:-20,1", "payload:-20,1: dm: the EE mass 20 kg must stay > 0"},
      {"gust:5,100,1", "gust:5,100,1: fc 100: expected a number in [0.01, 50] Hz"},
      {"gust:-5,2,1", "gust:-5,2,1: rms -5: expected a number in [0, 10000] N"},
      {"gust:5,2,1.5", "gust:5,2,1.5: seed 1.5: must be an integer"},
      {"gust:5,2,1e10", "gust:5,2,1e10: seed 1e+10: expected a number in [0, 4294967295]"},
      {"wind:3", "wind:3: kind 'wind': must be impulse:J,axis,t0[,duration], payload:dm,t0 or gust:rms,fc,seed"},
      {"impulse", "impulse: kind 'impulse': must be impulse:J,axis,t0[,duration], payload:dm,t0 or gust:rms,fc,seed"},
  };
  for (const BadSpec& c : cases) {
    const std::string dir = FreshDirectory("bad");
    const CommandRun run = RunCdpmDesign("simulate --duration 0.01 --disturbance '" + c.arguments + "' --out " + dir + "/sim");
    EXPECT_EQ(run.exit_code, 1) << c.arguments << ": " << run.err;
    EXPECT_EQ(FirstLine(run.err), prefix + c.expected_first_line);
    EXPECT_EQ(run.err.find('\n'), run.err.size() - 1) << "one line: " << run.err;
    EXPECT_FALSE(std::filesystem::exists(dir + "/sim")) << c.arguments;
  }
  // The flag without a value, more disturbances than the limit, --schedule-at without a hold.
  const std::string dir = FreshDirectory("other");
  CommandRun run = RunCdpmDesign("simulate --out " + dir + "/sim --disturbance");
  EXPECT_EQ(FirstLine(run.err), "cdpm-design simulate: error: simulate: --disturbance needs a value (SPEC)");
  std::string many;
  for (int k = 0; k < 17; ++k) many += " --disturbance impulse:1,x,1";
  run = RunCdpmDesign("simulate --out " + dir + "/sim" + many);
  EXPECT_EQ(FirstLine(run.err), "cdpm-design simulate: error: simulate: --disturbance: at most 16 per run");
  run = RunCdpmDesign("simulate --duration 0.01 --schedule-at 1 --out " + dir + "/sim");
  EXPECT_EQ(FirstLine(run.err), "cdpm-design simulate: error: simulate: --schedule-at needs a `hold` --trajectory and a --schedule");
  EXPECT_EQ(run.exit_code, 1);
}

TEST(DisturbanceFlag, ADisturbedRunReportsTheVibrationCaused) {
  const std::string dir = FreshDirectory("run");
  const std::string hold = HoldFile(dir, 1.0);
  const CommandRun run = RunCdpmDesign("simulate --trajectory " + hold + " --duration 1 --disturbance impulse:2,y,0.2 "
                                       "--disturbance=gust:0.5,2,7 --out " + dir + "/sim --json");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json printed = nlohmann::json::parse(run.out);
  const nlohmann::json written = nlohmann::json::parse(ReadWhole(dir + "/sim/summary.json"));
  EXPECT_EQ(printed["caused_rms_mm"], written["caused_rms_mm"]);
  EXPECT_EQ(written["disturbances"], nlohmann::json::array({"impulse:2,y,0.2", "gust:0.5,2,7"}));
  EXPECT_EQ(written["twin_status"], "completed");
  // The gust acts from t = 0, so the window starts there.
  EXPECT_EQ(written["disturbance_window_s"][0], 0.0);
  EXPECT_NEAR(written["disturbance_window_s"][1].get<double>(), 1.0, 1e-12);
  // The y impulse dominates: 2 N·s on 20 kg is 0.1 m/s, millimetres within 0.1 s.
  EXPECT_GT(written["caused_peak_mm"][1].get<double>(), 1.0);
  EXPECT_GT(written["caused_peak_mm"][1].get<double>(), 5.0 * written["caused_peak_mm"][0].get<double>());
  for (const char* key : {"caused_rms_mm", "caused_peak_mm", "caused_settling_time_s", "caused_settled"}) {
    EXPECT_EQ(written[key].size(), 3u) << key;
  }
  // The CSV's caused columns are the difference of the runs; the twin is at rest at the hold point,
  // so caused_y equals the EE's y error.
  const std::string csv = ReadWhole(dir + "/sim/timeseries.csv");
  const std::string header = csv.substr(0, csv.find('\n'));
  EXPECT_NE(header.find(",caused_x_mm,caused_y_mm,caused_z_mm"), std::string::npos) << header;
  EXPECT_EQ(csv.find("nan"), std::string::npos);

  // Undisturbed: none of the keys, no columns.
  const CommandRun plain = RunCdpmDesign("simulate --trajectory " + hold + " --duration 0.1 --out " + dir + "/plain --json");
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  EXPECT_EQ(plain.out.find("caused"), std::string::npos);
  EXPECT_EQ(plain.out.find("disturbance"), std::string::npos);
  EXPECT_EQ(ReadWhole(dir + "/plain/timeseries.csv").find("caused"), std::string::npos);
}

TEST(DisturbanceFlag, HoldWithAScheduleFreezesItsGainsAtTheHoldPoint) {
  const std::string dir = FreshDirectory("held");
  const std::string hold = HoldFile(dir, 0.2);
  const std::string schedule = std::string(CDPM_SOURCE_DIR) + "/schedules/paper-circle-max-damping.json";
  const CommandRun run = RunCdpmDesign("simulate --trajectory " + hold + " --controller schedule --schedule " + schedule +
                                       " --schedule-at 2.5 --out " + dir + "/sim --json");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find("holding the EE at (0, 0, 0) m with the schedule's gains at s = 2.5, frozen"), std::string::npos)
      << run.err;
  // At rest at the hold point's nominal configuration: the controller has nothing to correct.
  const nlohmann::json summary = nlohmann::json::parse(run.out);
  EXPECT_LT(summary["ee_error_max_mm"][0].get<double>(), 1e-3);
  EXPECT_LT(summary["winch_offset_peak_mm"].get<double>(), 1e-3);
}

}  // namespace
}  // namespace cdpm
