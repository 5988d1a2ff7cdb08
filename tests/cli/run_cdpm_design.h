#pragma once
// Runs build/bin/cdpm-design as a user would, for the tests of tests/cli/: the exit code, stdout
// and stderr, each captured whole.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace cdpm::testing {

struct CommandRun {
  int exit_code = -1;  // -1: the process did not exit normally
  std::string out, err;
};

inline std::string ReadWhole(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// `arguments` go through the shell as written. ctest runs every TEST in its own process, so the
// capture files are named after the process and the call.
inline CommandRun RunCdpmDesign(const std::string& arguments) {
  const std::string binary = std::string(CDPM_BINARY_DIR) + "/bin/cdpm-design";
  EXPECT_TRUE(std::filesystem::exists(binary)) << binary << " is missing: build cdpm-design first";
  static int call = 0;
  const std::string stem = ::testing::TempDir() + "/cdpm_design_run." + std::to_string(::getpid()) +
                           "." + std::to_string(call++);
  const int status =
      std::system((binary + " " + arguments + " > " + stem + ".out 2> " + stem + ".err").c_str());
  CommandRun run;
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.out = ReadWhole(stem + ".out");
  run.err = ReadWhole(stem + ".err");
  std::remove((stem + ".out").c_str());
  std::remove((stem + ".err").c_str());
  return run;
}

}  // namespace cdpm::testing
