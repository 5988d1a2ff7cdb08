#pragma once
// The schedule's design record ("design", docs/schedule-format.md): its rules, shared by
// GainSchedule::FromData and the reader. The runtime keeps the trajectory as text and checks only
// that it is a JSON object (the design tools own the trajectory format).
#include <nlohmann/json.hpp>
#include <string>

#include "cdpm/runtime/gain_schedule.h"

namespace cdpm::detail {

// How deep the trajectory object may nest (a trajectory file nests 3 levels): bounds the recursion
// of dump() and of the writer, so a hostile file cannot exhaust the stack.
constexpr int kMaxTrajectoryDepth = 32;

// Throws InputError("<path>: expected an object, ...") unless `trajectory` is a JSON object
// nested at most kMaxTrajectoryDepth levels deep.
void RequireTrajectoryObject(const nlohmann::json& trajectory, const std::string& path);

// Checks every field of `*record` against its rule, naming "<path>.<field>", and rewrites
// trajectory_json as the compact dump() of the object it holds, so that a schedule read back from
// its file has the same text.
void ValidateDesignRecord(const std::string& path, ScheduleDesignRecord* record);

}  // namespace cdpm::detail
