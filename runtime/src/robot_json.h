#pragma once
// Parsing a robot description already read as JSON (the gain-schedule file embeds one).
#include <nlohmann/json.hpp>
#include <string>

#include "cdpm/runtime/robot_description.h"

namespace cdpm::detail {

// ParseRobotJson without the text step: same validation, same messages under `where`.
RobotDescription ParseRobotJsonValue(const nlohmann::json& document, const std::string& where);

}  // namespace cdpm::detail
