// Hostile input to cdpm-design: malformed and extreme robot files, trajectory files and options
// (the table tests/cli/hostile/cases.tsv; schedule files: tests/runtime/data), and sweeps of
// extreme values over every numeric field of robot, trajectory and schedule files. The rules: never a signal or an abort, one line on stderr that names the path or the
// flag, no "nan" or "inf" in any message or output, and exit 0 only with finite figures.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "run_cdpm_design.h"

namespace cdpm {
namespace {

using cdpm::testing::CommandRun;
using cdpm::testing::RunCdpmDesign;

const std::string kSource = CDPM_SOURCE_DIR;
const std::string kData = kSource + "/tests/cli/hostile";

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size())) {
    text.replace(at, from.size(), to);
  }
  return text;
}

std::string FirstLine(const std::string& text) { return text.substr(0, text.find('\n')); }

std::string FreshDirectory(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/hostile." + std::to_string(::getpid()) + "." + name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

struct Case {
  std::string name, arguments, expected_stderr;
  int expected_exit = 0;
};

std::vector<Case> ReadCases() {
  std::ifstream in(kData + "/cases.tsv");
  std::vector<Case> cases;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> columns;
    std::stringstream row(line);
    std::string column;
    while (std::getline(row, column, '\t')) columns.push_back(column);
    if (columns.size() == 3) columns.emplace_back();  // an empty first line of stderr
    EXPECT_EQ(columns.size(), 4u) << line;
    if (columns.size() != 4) continue;
    cases.push_back({columns[0], columns[1], columns[3], std::stoi(columns[2])});
  }
  return cases;
}

// "nan", "-nan", "inf", "-inf" as words, in any case.
bool HasNonFiniteText(const std::string& text) {
  static const std::regex pattern("(^|[^a-z0-9_])-?(nan|inf)([^a-z0-9_]|$)", std::regex::icase);
  return std::regex_search(text, pattern);
}

TEST(HostileInput, EveryCaseOfTheTableFailsCleanlyWithItsMessage) {
  const std::vector<Case> cases = ReadCases();
  int robots = 0, trajectories = 0, schedules = 0, options = 0;
  for (const Case& c : cases) {
    robots += c.name.rfind("robot-", 0) == 0;
    trajectories += c.name.rfind("trajectory-", 0) == 0;
    schedules += c.name.rfind("schedule-", 0) == 0;
    options += c.name.rfind("cli-", 0) == 0;
  }
  EXPECT_GE(robots, 40);
  EXPECT_GE(trajectories, 30);
  EXPECT_GE(schedules, 60);
  EXPECT_GE(options, 60);
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name + ": cdpm-design " + c.arguments);
    const std::string tmp = FreshDirectory(c.name);
    auto expand = [&](const std::string& s) {
      return Replace(Replace(Replace(s, "{DATA}", kData), "{SRC}", kSource), "{TMP}", tmp);
    };
    const CommandRun run = RunCdpmDesign(expand(c.arguments));
    EXPECT_EQ(run.exit_code, c.expected_exit) << run.err;
    EXPECT_EQ(FirstLine(run.err), expand(c.expected_stderr));
    if (c.expected_exit != 0) {
      // A refused command leaves nothing behind (no output file, no temporary).
      EXPECT_TRUE(std::filesystem::is_empty(tmp)) << tmp;
    }
    std::filesystem::remove_all(tmp);
  }
}

TEST(HostileInput, OutputToADeviceLeavesTheDeviceAlone) {
  ASSERT_TRUE(std::filesystem::is_character_file("/dev/full"));
  const CommandRun run = RunCdpmDesign("synthesize --samples 2 --out /dev/full");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_TRUE(std::filesystem::is_character_file("/dev/full"));
}

// A crash between the write and the rename leaves "<file>.tmp.<pid>": the next write of the same
// file removes it when that process is gone, and keeps those of live processes.
TEST(HostileInput, StaleTemporariesOfDeadProcessesAreRemoved) {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ASSERT_GT(child, 0);
  ::waitpid(child, nullptr, 0);  // reaped: its pid names no process now
  const std::string dir = FreshDirectory("stale");
  const std::string dead = dir + "/summary.json.tmp." + std::to_string(child);
  const std::string alive = dir + "/summary.json.tmp." + std::to_string(::getpid());
  std::ofstream(dead) << "half";
  std::ofstream(alive) << "in progress";
  const CommandRun run = RunCdpmDesign("simulate --duration 0.01 --out " + dir);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_FALSE(std::filesystem::exists(dead));
  EXPECT_TRUE(std::filesystem::exists(alive));
  EXPECT_TRUE(std::filesystem::exists(dir + "/summary.json"));
  std::filesystem::remove_all(dir);
}

// Every finite figure of a JSON document; false at the first null (nlohmann writes NaN as null).
bool AllFinite(const nlohmann::json& value) {
  if (value.is_null()) return false;
  if (value.is_number()) return std::isfinite(value.get<double>());
  if (value.is_array() || value.is_object()) {
    for (const auto& item : value) {
      if (!AllFinite(item)) return false;
    }
  }
  return true;
}

// The extreme values of every sweep: the smallest subnormal to the largest double, and ±0.
const std::vector<double> kExtremes = {1e-320, 1e-16, 1e308, 1.7e308, 0.0, -0.0, -1.0};

struct SweepCount {
  int runs = 0, accepted = 0;
};

// Writes `base` with each of `fields` (JSON pointers) set to each extreme value to `file` and runs
// every command on it ({FILE} replaced by the file): never a signal nor an abort, one line on
// stderr when refused, no "nan" or "inf" in any output, and a JSON stdout (when `json_output`)
// whose figures are all finite.
SweepCount SweepNumericFields(const nlohmann::json& base, const std::vector<std::string>& fields,
                              const std::vector<std::string>& commands, const std::string& file) {
  SweepCount count;
  for (const std::string& field : fields) {
    for (const double value : kExtremes) {
      nlohmann::json document = base;
      document[nlohmann::json::json_pointer(field)] = value;
      std::ofstream(file) << document.dump(2);
      for (const std::string& command_template : commands) {
        const std::string command = Replace(command_template, "{FILE}", file);
        SCOPED_TRACE(field + " = " + nlohmann::json(value).dump() + ": " + command);
        const CommandRun run = RunCdpmDesign(command);
        ++count.runs;
        EXPECT_TRUE(run.exit_code == 0 || run.exit_code == 1) << run.exit_code << " " << run.err;
        if (run.exit_code != 0 && run.exit_code != 1) break;
        EXPECT_FALSE(HasNonFiniteText(run.err)) << run.err;
        EXPECT_FALSE(HasNonFiniteText(run.out)) << run.out;
        if (run.exit_code == 1) {
          EXPECT_EQ(run.err.find('\n'), run.err.size() - 1) << "one line: " << run.err;
          break;  // the next commands would refuse the same file
        }
        ++count.accepted;
        if (command.find("--json") != std::string::npos) {
          EXPECT_TRUE(AllFinite(nlohmann::json::parse(run.out))) << run.out;
        }
      }
    }
  }
  return count;
}

TEST(HostileInput, ExtremeValuesOfEveryNumericTrajectoryField) {
  const std::string dir = FreshDirectory("trajectory-sweep");
  const std::string file = dir + "/trajectory.json";
  // The trajectory printed, then a short simulation along it (its figures in summary.json).
  const std::vector<std::string> commands = {
      "trajectory --trajectory {FILE}",
      "simulate --trajectory {FILE} --duration 0.01 --elements 1 --json --out " + dir + "/sim"};
  const std::vector<std::pair<std::string, std::vector<std::string>>> files = {
      {"paper-circle.json", {"/center/0", "/center/1", "/center/2", "/radius", "/period", "/phase", "/version"}},
      {"line.json", {"/start/0", "/start/1", "/start/2", "/end/0", "/end/1", "/end/2", "/duration"}},
      {"waypoints-loop.json", {"/waypoints/0/t", "/waypoints/1/t", "/waypoints/4/t", "/waypoints/1/p/0",
                               "/waypoints/1/p/1", "/waypoints/1/p/2"}}};
  SweepCount total;
  for (const auto& [name, fields] : files) {
    std::ifstream in(kSource + "/examples/trajectories/" + name);
    const SweepCount count = SweepNumericFields(nlohmann::json::parse(in), fields, commands, file);
    total.runs += count.runs;
    total.accepted += count.accepted;
  }
  EXPECT_GT(total.accepted, 0);  // the sweep reaches the simulation (0 is a valid coordinate ...)
  std::filesystem::remove_all(dir);
}

TEST(HostileInput, ExtremeValuesOfEveryNumericScheduleField) {
  std::ifstream in(kSource + "/schedules/paper-circle.json");
  const nlohmann::json base = nlohmann::json::parse(in);
  std::vector<std::string> fields = {
      "/version", "/actuator/winch_lag", "/scheduling/s_min", "/scheduling/s_max",
      "/provenance/structural_damping/alpha", "/provenance/structural_damping/beta",
      "/provenance/elements_per_cable", "/design/samples", "/design/damping_target", "/design/decay_min",
      "/design/participation_min", "/design/gain_bound", "/design/trajectory/radius",
      "/robot/ee_mass", "/robot/cable/rho"};
  for (const std::string k : {"0", "39"}) {  // the first and the last sample
    for (const std::string f : {"/s", "/ee_position/0", "/lengths/0", "/tensions_ref/1", "/K_T/0/0",
                                "/K_T/2/3", "/K_L/0", "/min_ee_damping", "/spectral_abscissa"}) {
      fields.push_back("/samples/" + k + f);
    }
  }
  const std::string dir = FreshDirectory("schedule-sweep");
  const SweepCount count = SweepNumericFields(
      base, fields, {"eval --schedule {FILE} --s 9.9 --json"},  // between the last sample and the wrap
      dir + "/schedule.json");
  EXPECT_GT(count.accepted, 0);  // the sweep reaches the interpolation (0 is a valid gain ...)
  std::filesystem::remove_all(dir);
}

TEST(HostileInput, ExtremeValuesOfEveryNumericRobotField) {
  std::ifstream in(kSource + "/examples/robots/paper-case.json");
  nlohmann::json base = nlohmann::json::parse(in);
  base["cable_overrides"] = nlohmann::json::array({nullptr, {{"EA", 859200.0}, {"rho", 0.0419}}, nullptr, nullptr});
  const std::vector<std::string> fields = {
      "/anchors/0/0", "/anchors/0/1", "/anchors/0/2", "/ee_mass", "/cable/EA", "/cable/rho",
      "/cable_overrides/1/EA", "/cable_overrides/1/rho", "/elements_per_cable", "/rayleigh/alpha",
      "/rayleigh/beta", "/tension_limits/min", "/tension_limits/max", "/gravity"};
  const std::vector<double> values = {1e-320, 1e-16, 1e308, 1.7e308, 0.0, -0.0, -1.0};
  const std::string dir = FreshDirectory("sweep");
  int accepted = 0;
  for (const std::string& field : fields) {
    for (const double value : values) {
      nlohmann::json robot = base;
      robot[nlohmann::json::json_pointer(field)] = value;
      const std::string path = dir + "/robot.json";
      std::ofstream(path) << robot.dump(2);
      for (const std::string command : {"robot", "modes --json"}) {
        SCOPED_TRACE(field + " = " + nlohmann::json(value).dump() + ": " + command);
        const CommandRun run = RunCdpmDesign(command + " --robot " + path);
        ASSERT_TRUE(run.exit_code == 0 || run.exit_code == 1) << run.exit_code << " " << run.err;
        EXPECT_FALSE(HasNonFiniteText(run.err)) << run.err;
        EXPECT_FALSE(HasNonFiniteText(run.out)) << run.out;
        if (run.exit_code == 1) {
          EXPECT_EQ(run.err.find('\n'), run.err.size() - 1) << "one line: " << run.err;
        } else if (command != "robot") {
          ++accepted;
          EXPECT_TRUE(AllFinite(nlohmann::json::parse(run.out))) << run.out;
        }
      }
    }
  }
  EXPECT_GT(accepted, 0);  // the sweep reaches the model (0 is a valid alpha, beta, gravity ...)
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace cdpm
