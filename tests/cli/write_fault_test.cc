// SIGKILL at every write step of `synthesize` and `simulate` (the hook CDPM_FAULT_KILL_AT=k of
// runtime/internal/json/fault_injection.h: the k-th open, write, fsync, close or rename of
// WriteFileAtomically). For k = 1, 2, ... until a run completes, each killed run must leave the old
// output intact or the new one complete, simulate's pair must never look like one run when it is
// not (docs/simulate-command.md, "The output pair"), and no temporary may survive the next run.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cinttypes>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "run_cdpm_design.h"

namespace cdpm {
namespace {

using cdpm::testing::ReadWhole;

const std::string kSource = CDPM_SOURCE_DIR;
const std::string kBinary = std::string(CDPM_BINARY_DIR) + "/bin/cdpm-design";
constexpr int kMaxSteps = 100;  // a run writes at most two files of a few write calls each

struct Outcome {
  bool killed = false;  // by SIGKILL
  int exit_code = -1;   // when it exited
  pid_t pid = 0;
};

// Runs cdpm-design with `arguments`, CDPM_FAULT_KILL_AT=kill_at (0: unset), stdout and stderr
// to /dev/null, and a fixed SOURCE_DATE_EPOCH (so that two complete synthesize runs write the same
// bytes).
Outcome RunWithFault(const std::vector<std::string>& arguments, int kill_at) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (kill_at > 0) {
      ::setenv("CDPM_FAULT_KILL_AT", std::to_string(kill_at).c_str(), 1);
    } else {
      ::unsetenv("CDPM_FAULT_KILL_AT");
    }
    ::setenv("SOURCE_DATE_EPOCH", "1797069179", 1);
    std::freopen("/dev/null", "w", stdout);
    std::freopen("/dev/null", "w", stderr);
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(kBinary.c_str()));
    for (const std::string& a : arguments) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(kBinary.c_str(), argv.data());
    ::_exit(127);
  }
  Outcome outcome;
  outcome.pid = pid;
  int status = 0;
  ::waitpid(pid, &status, 0);
  outcome.killed = WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL;
  if (WIFEXITED(status)) outcome.exit_code = WEXITSTATUS(status);
  return outcome;
}

std::string FreshDirectory(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/write_fault." + std::to_string(::getpid()) + "." + name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// Names in `dir` containing ".tmp.".
std::vector<std::string> Temporaries(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.find(".tmp.") != std::string::npos) names.push_back(name);
  }
  return names;
}

// Only temporaries of process `pid` (the run just killed) may be there: those of earlier runs were
// removed by the run that followed them.
void ExpectOnlyTemporariesOf(const std::string& dir, pid_t pid) {
  for (const std::string& name : Temporaries(dir)) {
    const std::string suffix = ".tmp." + std::to_string(pid);
    EXPECT_TRUE(name.size() > suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0)
        << name << " survived a later run";
  }
}

// The paper robot with few elements per cable, so that each run takes a fraction of a second.
std::string SmallRobot(const std::string& dir, int elements) {
  std::ifstream in(kSource + "/examples/robots/paper-case.json");
  nlohmann::json robot = nlohmann::json::parse(in);
  robot["elements_per_cable"] = elements;
  const std::string path = dir + "/robot.json";
  std::ofstream(path) << robot.dump(2);
  return path;
}

std::string Fnv1a64(const std::string& bytes) {
  std::uint64_t hash = 14695981039346656037ull;
  for (const unsigned char c : bytes) hash = (hash ^ c) * 1099511628211ull;
  char text[32];
  std::snprintf(text, sizeof text, "fnv1a64:%016" PRIx64, hash);
  return text;
}

TEST(WriteFaults, SynthesizeKilledAtEveryWriteStep) {
  const std::string inputs = FreshDirectory("synthesize-inputs"), dir = FreshDirectory("synthesize");
  const std::string robot = SmallRobot(inputs, 1), out = dir + "/schedule.json";
  const std::vector<std::string> quick = {"--robot", robot, "--tie-tolerance", "0", "--threads", "1"};
  auto arguments = [&](const char* samples) {
    std::vector<std::string> a = {"synthesize", "--samples", samples, "--out", out};
    a.insert(a.end(), quick.begin(), quick.end());
    return a;
  };
  // The new output, from a run without faults; then the old one in its place.
  ASSERT_EQ(RunWithFault(arguments("2"), 0).exit_code, 0);
  const std::string fresh = ReadWhole(out);
  ASSERT_EQ(RunWithFault(arguments("3"), 0).exit_code, 0);
  const std::string old = ReadWhole(out);
  ASSERT_NE(old, fresh);

  int kills = 0;
  for (int k = 1; k <= kMaxSteps; ++k) {
    SCOPED_TRACE("killed before write step " + std::to_string(k));
    const Outcome run = RunWithFault(arguments("2"), k);
    const std::string now = ReadWhole(out);
    if (!run.killed) {
      EXPECT_EQ(run.exit_code, 0);
      EXPECT_EQ(now, fresh);
      EXPECT_TRUE(Temporaries(dir).empty());
      break;
    }
    ++kills;
    EXPECT_TRUE(now == old || now == fresh) << "a torn schedule file: " << now.size() << " bytes";
    ExpectOnlyTemporariesOf(dir, run.pid);
    ASSERT_LT(k, kMaxSteps) << "never completed";
  }
  // open, write, fsync, close, rename, open and fsync of the directory.
  EXPECT_GE(kills, 7);
  std::filesystem::remove_all(dir);
  std::filesystem::remove_all(inputs);
}

// The pair of a run: the summary's "timeseries" record names the series' size and checksum.
bool PairMatches(const std::string& summary_text, const std::string& series) {
  const nlohmann::json summary = nlohmann::json::parse(summary_text);
  const nlohmann::json& record = summary.at("timeseries");
  return record.at("file") == "timeseries.csv" && record.at("bytes") == series.size() &&
         record.at("fnv1a64") == Fnv1a64(series);
}

TEST(WriteFaults, SimulateKilledAtEveryWriteStep) {
  const std::string inputs = FreshDirectory("simulate-inputs"), dir = FreshDirectory("simulate");
  const std::string robot = SmallRobot(inputs, 2);
  auto arguments = [&](const char* duration) {
    return std::vector<std::string>{"simulate", "--robot", robot, "--duration", duration, "--out", dir};
  };
  // The new series (deterministic; the summary holds wall times, so it is not), then the old pair.
  ASSERT_EQ(RunWithFault(arguments("0.02"), 0).exit_code, 0);
  const std::string fresh_series = ReadWhole(dir + "/timeseries.csv");
  ASSERT_TRUE(PairMatches(ReadWhole(dir + "/summary.json"), fresh_series));
  ASSERT_EQ(RunWithFault(arguments("0.01"), 0).exit_code, 0);
  std::string old_series = ReadWhole(dir + "/timeseries.csv"), old_summary = ReadWhole(dir + "/summary.json");
  ASSERT_NE(old_series, fresh_series);
  ASSERT_TRUE(PairMatches(old_summary, old_series));

  int kills = 0, mismatched = 0;
  for (int k = 1; k <= kMaxSteps; ++k) {
    SCOPED_TRACE("killed before write step " + std::to_string(k));
    const Outcome run = RunWithFault(arguments("0.02"), k);
    const std::string series = ReadWhole(dir + "/timeseries.csv"), summary = ReadWhole(dir + "/summary.json");
    if (!run.killed) {
      EXPECT_EQ(run.exit_code, 0);
      EXPECT_EQ(series, fresh_series);
      EXPECT_TRUE(PairMatches(summary, series));
      EXPECT_TRUE(Temporaries(dir).empty());
      break;
    }
    ++kills;
    // Each file is whole: the old one or the new one.
    EXPECT_TRUE(series == old_series || series == fresh_series) << "a torn series: " << series.size() << " bytes";
    const bool summary_is_old = summary == old_summary;
    if (!summary_is_old) {
      // A new summary only ever stands beside its own series (written first).
      ASSERT_TRUE(nlohmann::json::accept(summary)) << "a torn summary";
      EXPECT_EQ(series, fresh_series);
      EXPECT_TRUE(PairMatches(summary, series));
    } else if (series == fresh_series) {
      // Killed between the two renames: the reader's check tells the pair is not one run.
      ++mismatched;
      EXPECT_FALSE(PairMatches(summary, series));
    } else {
      EXPECT_TRUE(PairMatches(summary, series));
    }
    ExpectOnlyTemporariesOf(dir, run.pid);
    ASSERT_LT(k, kMaxSteps) << "never completed";
  }
  EXPECT_GE(kills, 14);      // two files of 7 steps each
  EXPECT_GE(mismatched, 1);  // the window between the renames was hit, and detected
  std::filesystem::remove_all(dir);
  std::filesystem::remove_all(inputs);
}

}  // namespace
}  // namespace cdpm
