// The malformed corpus (tests/runtime/data/, also the fuzzer's seeds): every file is rejected with
// exactly the one-line message of expected-messages.txt, and every file is listed there.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "cdpm/runtime/gain_schedule.h"
#include "cdpm/runtime/input_error.h"

namespace cdpm {
namespace {

const std::filesystem::path kData = std::filesystem::path(CDPM_SOURCE_DIR) / "tests/runtime/data";

std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::map<std::string, std::string> ExpectedMessages() {
  std::map<std::string, std::string> expected;
  std::istringstream lines(ReadFile(kData / "expected-messages.txt"));
  std::string line;
  while (std::getline(lines, line)) {
    if (line.empty() || line[0] == '#') continue;
    const auto tab = line.find('\t');
    if (tab == std::string::npos) {
      ADD_FAILURE() << "bad manifest line: " << line;
      continue;
    }
    expected[line.substr(0, tab)] = line.substr(tab + 1);
  }
  return expected;
}

TEST(MalformedSchedules, CorpusIsLargeAndFullyListed) {
  const auto expected = ExpectedMessages();
  EXPECT_GE(expected.size(), 30u);
  for (const auto& entry : std::filesystem::directory_iterator(kData)) {
    const std::string name = entry.path().filename().string();
    if (name == "expected-messages.txt") continue;
    if (name.rfind("ws-", 0) == 0) continue;  // the workspace corpus (workspace_schedule_test.cc)
    EXPECT_EQ(expected.count(name), 1u) << name << " has no expected message";
  }
}

TEST(MalformedSchedules, EachIsRejectedWithItsMessage) {
  for (const auto& [name, message] : ExpectedMessages()) {
    const std::filesystem::path path = kData / name;
    ASSERT_TRUE(std::filesystem::exists(path)) << name;
    try {
      ParseGainSchedule(ReadFile(path));
      ADD_FAILURE() << name << ": accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()), message) << name;
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << name << ": not one line";
    } catch (const std::exception& e) {
      ADD_FAILURE() << name << ": not an InputError: " << e.what();
    }
  }
}

}  // namespace
}  // namespace cdpm
