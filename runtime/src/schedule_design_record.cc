#include "schedule_design_record.h"

#include <cmath>
#include <vector>

#include "json/json_field.h"
#include "schedule_format.h"

namespace cdpm::detail {
namespace {

const std::vector<std::string> kIkMethods = {"massless", "sag"};
const std::vector<std::string> kStructures = {"full", "diagonal"};
const std::vector<std::string> kStructuralDamping = {"robot", "given", "assumed", "none"};

// JsonField::OneOf's rule and message, for a value already read.
void RequireOneOf(const std::string& path, const std::string& value,
                  const std::vector<std::string>& choices) {
  JsonField(nlohmann::json(value), path).OneOf(choices);
}

void RequireFraction(const std::string& path, double x) {
  if (!(std::isfinite(x) && x >= 0 && x <= 1)) Fail(path, "expected a number in [0, 1], got " + Num(x));
}

// True when `value` nests at most `max_depth` levels of arrays and objects (a scalar: 0); the
// recursion stops at the limit.
bool NestsAtMost(const nlohmann::json& value, int max_depth) {
  if (!value.is_array() && !value.is_object()) return true;
  if (max_depth <= 0) return false;
  for (const auto& element : value) {
    if (!NestsAtMost(element, max_depth - 1)) return false;
  }
  return true;
}

}  // namespace

void RequireTrajectoryObject(const nlohmann::json& trajectory, const std::string& path) {
  if (!trajectory.is_object()) Fail(path, "expected an object, got " + DescribeJson(trajectory));
  if (!NestsAtMost(trajectory, kMaxTrajectoryDepth)) {
    Fail(path, "expected an object nested at most " + std::to_string(kMaxTrajectoryDepth) +
                   " levels deep");
  }
}

void ValidateDesignRecord(const std::string& path, ScheduleDesignRecord* record) {
  const std::string trajectory_path = path + ".trajectory";
  const nlohmann::json trajectory =
      nlohmann::json::parse(record->trajectory_json, nullptr, /*allow_exceptions=*/false);
  if (trajectory.is_discarded()) {
    Fail(trajectory_path, "expected the text of a JSON object, got text that is not JSON");
  }
  RequireTrajectoryObject(trajectory, trajectory_path);
  record->trajectory_json = trajectory.dump();
  RequireOneOf(path + ".ik", record->ik, kIkMethods);
  if (record->goal.empty()) Fail(path + ".goal", "expected a non-empty string, got \"\"");
  RequireOneOf(path + ".structure", record->structure, kStructures);
  if (record->samples < 2) {
    Fail(path + ".samples", "expected an integer >= 2, got " + std::to_string(record->samples));
  }
  RequireFraction(path + ".damping_target", record->damping_target);
  if (!(std::isfinite(record->decay_min) && record->decay_min >= 0)) {
    Fail(path + ".decay_min", "expected a non-negative number, got " + Num(record->decay_min));
  }
  RequireFraction(path + ".participation_min", record->participation_min);
  if (!(std::isfinite(record->gain_bound) && record->gain_bound > 0)) {
    Fail(path + ".gain_bound", "expected a positive number, got " + Num(record->gain_bound));
  }
  RequireOneOf(path + ".structural_damping", record->structural_damping, kStructuralDamping);
  for (std::size_t i = 0; i < record->reach_caps.size(); ++i) {
    const ScheduleTargetCap& c = record->reach_caps[i];
    const std::string at = path + ".reach_caps[" + std::to_string(i) + "]";
    if (c.target != "decay_min" && c.target != "damping_target") {
      Fail(at + ".target", "expected \"decay_min\" or \"damping_target\", got \"" + c.target + "\"");
    }
    if (!(c.margin > 0 && c.margin <= 1)) Fail(at + ".margin", "expected a number in (0, 1], got " + Num(c.margin));
    const double capped = c.target == "decay_min" ? record->decay_min : record->damping_target;
    if (!(capped < c.requested)) {
      Fail(at + ".requested", "expected more than the record's " + c.target + " " + Num(capped) +
                                  " (a cap lowers a target), got " + Num(c.requested));
    }
  }
  if (record->vibration) {
    const ScheduleVibrationWeights& w = *record->vibration;
    const std::string v = path + ".vibration";
    auto weight = [](const std::string& at, double x) {
      if (!(std::isfinite(x) && x >= 0)) Fail(at, "expected a non-negative number, got " + Num(x));
    };
    weight(v + ".rate_weight", w.rate_weight);
    weight(v + ".offset_weight", w.offset_weight);
    for (int i = 0; i < 3; ++i) weight(v + ".impulse_weights[" + std::to_string(i) + "]", w.impulse_weights[i]);
    weight(v + ".start_weight", w.start_weight);
    weight(v + ".tension_weight", w.tension_weight);
    if (w.continuity) weight(v + ".continuity", *w.continuity);
    if (w.repair_damping_margin_max) RequireFraction(v + ".repair_damping_margin_max", *w.repair_damping_margin_max);
    if (w.impulse_weights[0] + w.impulse_weights[1] + w.impulse_weights[2] + w.start_weight <= 0) {
      Fail(v, "expected at least one direction weight > 0 (impulse_weights, start_weight)");
    }
  }
}

}  // namespace cdpm::detail
