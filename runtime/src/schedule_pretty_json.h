#pragma once
// The text layout of both schedule files (docs/schedule-format.md, "Writing"; the time schedule's
// gain_schedule_writer.cc and the workspace schedule's workspace_schedule_writer.cc).
#include <string>

#include <nlohmann/json.hpp>

namespace cdpm::detail {

// Objects one key per line; arrays of numbers (or of arrays of numbers) on one line; arrays of
// objects one compact element per line: readable, and diff-friendly for 1000 samples. `indent`:
// the column of the value's opening bracket.
std::string PrettyJson(const nlohmann::ordered_json& value, int indent);

}  // namespace cdpm::detail
