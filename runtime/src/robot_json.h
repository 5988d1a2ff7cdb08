#pragma once
// Parsing a robot description already read as JSON (the gain-schedule file embeds one).
#include <nlohmann/json.hpp>
#include <string>

#include "cdpm/runtime/robot_description.h"

namespace cdpm::detail {

// ParseRobotJson without the text step: same validation, same messages under `where`. A robot
// file rejects unknown keys (ParseRobotJson), and so does the gain schedule for its embedded robot
// (docs/schedule-format.md); `reject_unknown_keys` false accepts them. A version-2 robot (a rigid
// platform) is refused unless `allow_platform`: a schedule cannot carry one in this version
// ("rigid platforms are not supported here in this version (point-mass robots only)").
RobotDescription ParseRobotJsonValue(const nlohmann::json& document, const std::string& where,
                                     bool reject_unknown_keys = false, bool allow_platform = false);

}  // namespace cdpm::detail
