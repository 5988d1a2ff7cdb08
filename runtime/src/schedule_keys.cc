#include "schedule_keys.h"

#include "known_keys.h"

namespace cdpm::detail {

const std::vector<std::string>& ScheduleRootKeys() {
  static const std::vector<std::string> keys = {"format",     "version",    "robot",  "robot_fingerprint",
                                                "actuator",   "scheduling", "sensors",    "provenance",
                                                "design",     "samples"};
  return keys;
}

const std::vector<std::string>& ScheduleActuatorKeys() {
  static const std::vector<std::string> keys = {"model", "winch_lag"};
  return keys;
}

const std::vector<std::string>& ScheduleSchedulingKeys() {
  static const std::vector<std::string> keys = {"variable",      "s_min", "s_max", "periodic",
                                                "interpolation", "nominal_interpolation"};
  return keys;
}

const std::vector<std::string>& ScheduleProvenanceKeys() {
  static const std::vector<std::string> keys = {"goal",         "solver", "structural_damping", "elements_per_cable",
                                                "tool_version", "date",   "extras"};
  return keys;
}

const std::vector<std::string>& ScheduleStructuralDampingKeys() {
  static const std::vector<std::string> keys = {"alpha", "beta"};
  return keys;
}

const std::vector<std::string>& ScheduleDesignKeys() {
  static const std::vector<std::string> keys = {"trajectory",     "ik",          "goal",
                                                "structure",      "samples",     "damping_target",
                                                "decay_min",      "participation_min", "gain_bound",
                                                "structural_damping", "vibration", "reach_caps"};
  return keys;
}

const std::vector<std::string>& ScheduleReachCapKeys() {
  static const std::vector<std::string> keys = {"target", "requested", "reached", "margin", "s",
                                                "mode_frequency_hz", "mode_participation",
                                                "samples_missed"};
  return keys;
}

const std::vector<std::string>& ScheduleVibrationKeys() {
  static const std::vector<std::string> keys = {"rate_weight", "offset_weight", "impulse_weights",
                                                "start_weight", "tension_weight", "continuity",
                                                "repair_damping_margin_max"};
  return keys;
}

const std::vector<std::string>& ScheduleSampleKeys() {
  static const std::vector<std::string> keys = {"s",   "ee_position", "ee_orientation", "lengths",        "tensions_ref",
                                                "K_T", "K_L",         "K_A",            "anchor_tensions_ref",
                                                "K_V", "ee_velocity_ref", "min_ee_damping", "spectral_abscissa"};
  return keys;
}

const std::vector<std::string>& WorkspaceRootKeys() {
  static const std::vector<std::string> keys = {"format",     "version",    "robot",      "robot_fingerprint",
                                                "actuator",   "scheduling", "sensors",    "provenance",
                                                "design",     "nodes",      "nominal_grid"};
  return keys;
}

const std::vector<std::string>& WorkspaceNodeKeys() {
  static const std::vector<std::string> keys = {
      "index", "ee_position", "feasible", "reason", "lengths", "tensions_ref", "lengths_acc", "tensions_acc",
      "K_T",   "K_L",         "K_A",      "anchor_tensions_ref", "anchor_tensions_acc", "min_ee_damping",
      "min_ee_decay", "spectral_abscissa"};
  return keys;
}

namespace {

// Checks `parent[key]` when it is an object.
void CheckMember(const nlohmann::json& parent, const std::string& parent_path, const char* key,
                 const std::vector<std::string>& known) {
  const auto it = parent.find(key);
  if (it == parent.end() || !it->is_object()) return;
  RejectKeysNotIn(JsonField(*it, parent_path + "." + key), known);
}

}  // namespace

void RejectUnknownScheduleKeys(const nlohmann::json& document, const std::string& where) {
  if (!document.is_object()) return;
  RejectKeysNotIn(JsonField(document, where), ScheduleRootKeys());
  CheckMember(document, where, "actuator", ScheduleActuatorKeys());
  CheckMember(document, where, "scheduling", ScheduleSchedulingKeys());
  CheckMember(document, where, "provenance", ScheduleProvenanceKeys());
  if (const auto provenance = document.find("provenance");
      provenance != document.end() && provenance->is_object()) {
    CheckMember(*provenance, where + ".provenance", "structural_damping", ScheduleStructuralDampingKeys());
  }
  CheckMember(document, where, "design", ScheduleDesignKeys());
  if (const auto design = document.find("design"); design != document.end() && design->is_object()) {
    CheckMember(*design, where + ".design", "vibration", ScheduleVibrationKeys());
    if (const auto caps = design->find("reach_caps"); caps != design->end() && caps->is_array()) {
      for (std::size_t i = 0; i < caps->size(); ++i) {
        if (!(*caps)[i].is_object()) continue;
        RejectKeysNotIn(JsonField((*caps)[i], where + ".design.reach_caps[" + std::to_string(i) + "]"),
                        ScheduleReachCapKeys());
      }
    }
  }
  if (const auto samples = document.find("samples"); samples != document.end() && samples->is_array()) {
    for (std::size_t k = 0; k < samples->size(); ++k) {
      const nlohmann::json& sample = (*samples)[k];
      if (!sample.is_object()) continue;
      RejectKeysNotIn(JsonField(sample, where + ".samples[" + std::to_string(k) + "]"), ScheduleSampleKeys());
    }
  }
}

}  // namespace cdpm::detail
