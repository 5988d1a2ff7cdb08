#pragma once
// What the schedule file's reader, writer and validation share (docs/schedule-format.md): the
// format's name and version, the root of every message path, and how a message names a number.
#include <string>
#include <vector>

#include "cdpm/runtime/gain_schedule.h"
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

// Every value of the format's enumerations, in the order the messages list them.
constexpr ActuatorKind kActuatorKinds[] = {ActuatorKind::kRate, ActuatorKind::kLength};
constexpr Interpolation kInterpolations[] = {Interpolation::kLinear, Interpolation::kPchip,
                                             Interpolation::kSpline};

// The names of `values` (ActuatorKindName, InterpolationName): the choices of a JsonField::OneOf.
template <typename Enum, std::size_t kCount>
std::vector<std::string> EnumNames(const Enum (&values)[kCount], const char* (*name)(Enum)) {
  std::vector<std::string> names;
  for (const Enum value : values) names.emplace_back(name(value));
  return names;
}

inline std::string SamplePath(std::size_t k) {
  return std::string(kScheduleRoot) + ".samples[" + std::to_string(k) + "]";
}

}  // namespace cdpm::detail
