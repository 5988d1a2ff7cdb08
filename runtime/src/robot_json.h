#pragma once
// Parsing a robot description already read as JSON (the gain-schedule file embeds one).
#include <nlohmann/json.hpp>
#include <string>

#include "cdpm/runtime/robot_description.h"

namespace cdpm::detail {

// ParseRobotJson without the text step: same validation, same messages under `where`. A robot
// file rejects unknown keys (ParseRobotJson); a robot embedded in another file follows that
// file's rule (the gain schedule ignores unknown fields, docs/schedule-format.md).
RobotDescription ParseRobotJsonValue(const nlohmann::json& document, const std::string& where,
                                     bool reject_unknown_keys = false);

}  // namespace cdpm::detail
