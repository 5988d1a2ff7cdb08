#pragma once
// What the schedule file's reader, writer and validation share (docs/schedule-format.md): the
// format's name and version, the root of every message path, and how a message names a number.
#include <string>

#include "cdpm/runtime/input_error.h"
#include "json/json_field.h"

namespace cdpm::detail {

constexpr int kScheduleFormatVersion = 1;
constexpr const char* kScheduleFormatName = "cdpm-gain-schedule";
constexpr const char* kScheduleRoot = "schedule";  // FromData's paths start here

// A number in a message: the shortest text that reads back to the same double.
inline std::string Num(double x) { return ShortestDouble(x); }

[[noreturn]] inline void Fail(const std::string& path, const std::string& message) {
  throw InputError(path + ": " + message);
}

inline std::string SamplePath(std::size_t k) {
  return std::string(kScheduleRoot) + ".samples[" + std::to_string(k) + "]";
}

}  // namespace cdpm::detail
