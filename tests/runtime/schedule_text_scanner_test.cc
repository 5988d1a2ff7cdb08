// The schedule reader's fast path (runtime/src/schedule_text_scanner.h) against the DOM reader it
// falls back to: on the stored schedules, on every number form JSON allows, and on thousands of
// damaged texts, ParseGainSchedule must give what the DOM reader gives — the same data bit for
// bit, or the same one-line message.
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "cdpm/runtime/gain_schedule.h"
#include "cdpm/runtime/input_error.h"
#include "gain_schedule_dom_reader.h"
#include "json/json_field.h"

namespace cdpm {
namespace {

using detail::ReadTextFile;

const std::string kSource = CDPM_SOURCE_DIR;

// What a reader makes of the text: the written schedule (shortest round-trip numbers, so equal
// text is equal bits, -0 included) or "error: <message>".
template <typename Reader>
std::string Outcome(Reader read, const std::string& text) {
  try {
    return GainScheduleToJson(read(text));
  } catch (const InputError& e) {
    return std::string("error: ") + e.what();
  }
}

std::string FastOutcome(const std::string& text) {
  return Outcome([](const std::string& t) { return ParseGainSchedule(t, "schedule"); }, text);
}
std::string DomOutcome(const std::string& text) {
  return Outcome([](const std::string& t) { return detail::ParseGainScheduleThroughDom(t, "schedule"); }, text);
}

// Every occurrence of `from` replaced by `to`.
std::string ReplaceAll(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size())) {
    text.replace(at, from.size(), to);
  }
  return text;
}

TEST(ScheduleTextScanner, StoredSchedulesReadAsTheDomReadsThem) {
  for (const char* file : {"/examples/schedules/example-rate.json", "/examples/schedules/example-length.json",
                           "/schedules/paper-circle.json", "/schedules/paper-circle-max-damping.json",
                           "/schedules/redundant-eight.json",
                           "/schedules/three-cable.json", "/tests/runtime/sensors/triangle-all-sensors.json"}) {
    const std::string text = ReadTextFile(kSource + file);
    const std::string fast = FastOutcome(text);
    EXPECT_EQ(fast.rfind("error", 0), std::string::npos) << file << ": " << fast.substr(0, 200);
    EXPECT_EQ(fast, DomOutcome(text)) << file;
    // A key spelt with an escape is left to the DOM reader by the fast path: the same data again.
    EXPECT_EQ(fast, FastOutcome(ReplaceAll(text, "\"s\":", "\"\\u0073\":"))) << file;
  }
}

TEST(ScheduleTextScanner, EveryNumberFormReadsAsNlohmannReadsIt) {
  const std::string text = ReadTextFile(kSource + "/examples/schedules/example-length.json");
  // K_T accepts any finite number: integers (nlohmann keeps them as int64, "-0" becomes +0),
  // beyond int64 (read as a double), exponents of both cases and signs, 2^53 + 1 (rounds to
  // even), subnormals, underflow to zero.
  const char* forms[] = {"-0",        "-0.0",          "0e0",           "1E2",          "-1e+2",
                         "0.1e1",     "2.5E-3",        "9007199254740993", "-9223372036854775809",
                         "123456789012345678901234567890", "1e-310", "4.9e-324", "1e-400",
                         "-2.2250738585072011e-308", "17976931348623157e292", "0.30000000000000004"};
  const std::string first = "\"K_T\":[[";
  const std::size_t at = text.find(first);
  ASSERT_NE(at, std::string::npos);
  const std::size_t end = text.find(',', at + first.size());
  for (const char* form : forms) {
    std::string changed = text;
    changed.replace(at + first.size(), end - at - first.size(), form);
    const std::string fast = FastOutcome(changed);
    EXPECT_EQ(fast, DomOutcome(changed)) << form;
    EXPECT_EQ(fast.rfind("error", 0), std::string::npos) << form << ": " << fast.substr(0, 200);
  }
}

// Truncations and single-byte damage all over a small schedule, and byte pairs swapped: the
// fast path must agree with the DOM reader on each (accepting exactly what it accepts).
TEST(ScheduleTextScanner, DamagedTextsGetTheDomReadersOutcome) {
  const std::string text = ReadTextFile(kSource + "/examples/schedules/example-length.json");
  std::string replacements = "\"\\,:[]{}-+.eE0159 \t\nxn";
  replacements += '\0';
  int compared = 0, accepted = 0;
  for (std::size_t cut = 0; cut < text.size(); cut += 7) {
    const std::string damaged = text.substr(0, cut);
    ASSERT_EQ(FastOutcome(damaged), DomOutcome(damaged)) << "truncated at " << cut;
    ++compared;
  }
  std::mt19937 random(20261222);
  for (int trial = 0; trial < 3000; ++trial) {
    std::string damaged = text;
    const std::size_t at = random() % damaged.size();
    if (trial % 3 == 2) {
      std::swap(damaged[at], damaged[(at + 1) % damaged.size()]);
    } else {
      damaged[at] = replacements[random() % replacements.size()];
    }
    const std::string fast = FastOutcome(damaged);
    ASSERT_EQ(fast, DomOutcome(damaged)) << "damaged at " << at << " (trial " << trial << ")";
    accepted += fast.rfind("error", 0) == std::string::npos;
    ++compared;
  }
  // Both kinds of outcome were exercised (many damages, e.g. in whitespace or a digit, still load).
  EXPECT_GT(accepted, 100);
  EXPECT_LT(accepted, compared - 1000);
}

TEST(ScheduleTextScanner, DuplicateKeysAreStillRefused) {
  const std::string text = ReadTextFile(kSource + "/examples/schedules/example-length.json");
  const std::string root = ReplaceAll(text, "\"version\": 1,", "\"version\": 1, \"version\": 1,");
  EXPECT_EQ(FastOutcome(root), "error: schedule: duplicate key \"version\"");
  std::string sample = text;
  sample.replace(sample.find("\"s\":"), 4, "\"s\": 0, \"s\":");
  EXPECT_EQ(FastOutcome(sample), "error: schedule.samples[0]: duplicate key \"s\"");
  std::string samples = text;
  samples.replace(samples.find("\"samples\":"), 10, "\"samples\": [], \"samples\":");
  EXPECT_EQ(FastOutcome(samples), "error: schedule: duplicate key \"samples\"");
}

}  // namespace
}  // namespace cdpm
