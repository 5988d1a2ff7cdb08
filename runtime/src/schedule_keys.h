#pragma once
// The keys a schedule file may hold, object by object (docs/schedule-format.md, "Unknown keys").
// A key the format gains is added to its list here, and nowhere else.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace cdpm::detail {

// The keys of each object of a schedule file. Free-form objects (provenance.extras) and the
// design record's trajectory (the design tools' trajectory format, which rejects unknown keys
// itself) are not listed; the embedded robot follows the robot file's rule (robot_json.h).
const std::vector<std::string>& ScheduleRootKeys();
const std::vector<std::string>& ScheduleActuatorKeys();
const std::vector<std::string>& ScheduleSchedulingKeys();
const std::vector<std::string>& ScheduleProvenanceKeys();
const std::vector<std::string>& ScheduleStructuralDampingKeys();  // provenance.structural_damping
const std::vector<std::string>& ScheduleDesignKeys();             // the design record
const std::vector<std::string>& ScheduleReachCapKeys();           // design.reach_caps[i]
const std::vector<std::string>& ScheduleVibrationKeys();          // design.vibration
const std::vector<std::string>& ScheduleSampleKeys();             // samples[k]
// The workspace schedule's root and nodes[k] (its reader checks those two).
const std::vector<std::string>& WorkspaceRootKeys();
const std::vector<std::string>& WorkspaceNodeKeys();

// Throws InputError("<where>.<path>: unknown key \"k\" (did you mean \"x\"?)") at the first key
// of a schedule document not in its object's list (known_keys.h). Values of the wrong type are
// left to the reader, which names them with its own message.
void RejectUnknownScheduleKeys(const nlohmann::json& document, const std::string& where);

}  // namespace cdpm::detail
