#include "cdpm/runtime/robot_description.h"

#include <algorithm>
#include <cinttypes>
#include <cmath>
#include <cstdio>

#include "cdpm/runtime/input_error.h"
#include "json/json_field.h"
#include "known_keys.h"
#include "robot_json.h"

namespace cdpm {
namespace {

using detail::JsonField;
using nlohmann::json;

constexpr double kDuplicateAnchorDistance = 1e-6;  // [m]

std::string Num(double x) { return detail::ShortestDouble(x); }

void Require(bool ok, const std::string& path, const std::string& message) {
  if (!ok) throw InputError(path + ": " + message);
}

// "in [0.001, 100000] kg"
std::string RangeText(const RobotLimit& limit) {
  return std::string("in [") + Num(limit.min) + ", " + Num(limit.max) + "]" +
         (limit.unit[0] != '\0' ? " " : "") + limit.unit;
}

bool InRange(double x, const RobotLimit& limit) {
  return std::isfinite(x) && x >= limit.min && x <= limit.max;
}

void RequireInRange(double x, const RobotLimit& limit, const std::string& path) {
  Require(InRange(x, limit), path, "expected a number " + RangeText(limit) + ", got " + Num(x));
}

// A number of the file within its documented range (robot_description.h, docs/robot-format.md).
double Bounded(const JsonField& field, const RobotLimit& limit) {
  if (!field.json().is_number()) field.FailExpected("a number " + RangeText(limit));
  const double x = field.json().get<double>();
  if (!InRange(x, limit)) field.FailExpected("a number " + RangeText(limit));
  return x;
}

// Unknown keys are errors in a strict parse (known_keys.h).
void RejectUnknownKeys(bool strict, const JsonField& field, const std::vector<std::string>& known) {
  field.RequireObject();
  if (strict) detail::RejectKeysNotIn(field, known);
}

CableProperties ParseCableProperties(bool strict, const JsonField& field,
                                     const CableProperties& defaults) {
  RejectUnknownKeys(strict, field, {"EA", "rho"});
  CableProperties c = defaults;
  if (auto ea = field.Optional("EA")) c.axial_stiffness = Bounded(*ea, kRobotLimits.axial_stiffness);
  if (auto rho = field.Optional("rho")) {
    c.mass_per_length = rho->json().is_number() && rho->json().get<double>() == 0.0
                            ? 0.0
                            : Bounded(*rho, kRobotLimits.mass_per_length);
  }
  return c;
}

json CableJson(const CableProperties& c) {
  return json{{"EA", c.axial_stiffness}, {"rho", c.mass_per_length}};
}

}  // namespace

const char* MassModelName(MassModel model) {
  return model == MassModel::kLumped ? "lumped" : "consistent";
}

RobotDescription PaperRobot() {
  constexpr double a = 40.0, b = 30.0, h = 10.0;
  RobotDescription robot;
  robot.name = "paper-case";
  robot.anchors = {{a / 2, b / 2, h}, {-a / 2, b / 2, h}, {-a / 2, -b / 2, h}, {a / 2, -b / 2, h}};
  robot.ee_mass = 20.0;
  const CableProperties cable{5.37e-6 * 160.0e9, 4.19e-2};  // A = 5.37 mm^2, E = 160 GPa
  robot.cables.assign(4, cable);
  robot.elements_per_cable = 5;
  robot.mass_model = MassModel::kLumped;
  robot.tension_min = 10.0;
  robot.tension_max = 2000.0;
  return robot;
}

void ValidateRobot(const RobotDescription& r, const std::string& where) {
  const RobotLimits& lim = kRobotLimits;
  const int n_cables = r.num_cables();
  Require(n_cables >= 3 && n_cables <= lim.max_cables, where + ".anchors",
          "expected 3 to " + std::to_string(lim.max_cables) + " anchors, got " +
              std::to_string(n_cables));
  for (int i = 0; i < n_cables; ++i) {
    const std::string path = where + ".anchors[" + std::to_string(i) + "]";
    for (int k = 0; k < 3; ++k) {
      Require(InRange(r.anchors[i][k], lim.anchor_coordinate), path,
              "expected 3 numbers " + RangeText(lim.anchor_coordinate) + ", got " +
                  Num(r.anchors[i][k]));
    }
    for (int j = 0; j < i; ++j) {
      Require((r.anchors[i] - r.anchors[j]).norm() > kDuplicateAnchorDistance, path,
              "duplicates anchors[" + std::to_string(j) + "]");
    }
  }
  Require(static_cast<int>(r.cables.size()) == n_cables, where + ".cables",
          "expected " + std::to_string(n_cables) + " entries (one per anchor), got " +
              std::to_string(r.cables.size()));
  RequireInRange(r.ee_mass, lim.ee_mass, where + ".ee_mass");
  // Code may go beyond the file's limit by the validation's doubled-elements variant.
  Require(r.elements_per_cable >= 1 && r.elements_per_cable <= 2 * lim.max_elements_per_cable,
          where + ".elements_per_cable",
          "expected an integer in [1, " + std::to_string(2 * lim.max_elements_per_cable) +
              "], got " + std::to_string(r.elements_per_cable));
  for (int i = 0; i < n_cables; ++i) {
    const std::string path = where + ".cables[" + std::to_string(i) + "]";
    const CableProperties& c = r.cables[i];
    RequireInRange(c.axial_stiffness, lim.axial_stiffness, path + ".EA");
    Require(c.mass_per_length == 0.0 || InRange(c.mass_per_length, lim.mass_per_length),
            path + ".rho",
            "expected 0 or a number " + RangeText(lim.mass_per_length) + ", got " +
                Num(c.mass_per_length));
    // Interior nodes of a massless cable would have no inertia (a singular mass matrix).
    Require(c.mass_per_length > 0 || r.elements_per_cable == 1, path + ".rho",
            "rho = 0 needs elements_per_cable = 1 (massless interior nodes), got " +
                std::to_string(r.elements_per_cable) + " elements");
  }
  RequireInRange(r.rayleigh_alpha, lim.rayleigh_alpha, where + ".rayleigh.alpha");
  RequireInRange(r.rayleigh_beta, lim.rayleigh_beta, where + ".rayleigh.beta");
  RequireInRange(r.tension_min, lim.tension, where + ".tension_limits.min");
  RequireInRange(r.tension_max, lim.tension, where + ".tension_limits.max");
  Require(r.tension_max > r.tension_min, where + ".tension_limits.max",
          "expected a number greater than min = " + Num(r.tension_min) + ", got " +
              Num(r.tension_max));
  RequireInRange(r.gravity, lim.gravity, where + ".gravity");
}

RobotDescription ParseRobotJson(const std::string& json_text, const std::string& where) {
  return detail::ParseRobotJsonValue(detail::ParseJsonText(json_text, where), where,
                                     /*reject_unknown_keys=*/true);
}

RobotDescription detail::ParseRobotJsonValue(const json& document, const std::string& where,
                                             bool reject_unknown_keys) {
  const RobotLimits& lim = kRobotLimits;
  const JsonField root(document, where);
  const bool strict = reject_unknown_keys;
  RejectUnknownKeys(strict, root, {"format", "version", "name", "anchors", "ee_mass", "cable",
                           "cable_overrides", "elements_per_cable", "mass_model", "rayleigh",
                           "tension_limits", "gravity"});
  if (root["format"].String() != "cdpm-robot") root["format"].FailExpected("\"cdpm-robot\"");
  if (root["version"].Integer(1) != 1) root["version"].FailExpected("1 (the only version)");

  RobotDescription r;
  if (auto name = root.Optional("name")) r.name = name->String();
  const JsonField anchors = root["anchors"];
  const std::size_t n_cables = anchors.ArraySize(3);
  if (n_cables > static_cast<std::size_t>(lim.max_cables)) {
    anchors.Fail("expected at most " + std::to_string(lim.max_cables) + " anchors, got " +
                 std::to_string(n_cables));
  }
  for (std::size_t i = 0; i < n_cables; ++i) {
    const JsonField anchor = anchors[i];
    anchor.RequireArraySize(3);
    Eigen::Vector3d a;
    for (std::size_t k = 0; k < 3; ++k) a[k] = Bounded(anchor[k], lim.anchor_coordinate);
    r.anchors.push_back(a);
  }
  r.ee_mass = Bounded(root["ee_mass"], lim.ee_mass);
  const JsonField cable = root["cable"];
  cable.RequireObject();
  RejectUnknownKeys(strict, cable, {"EA", "rho"});
  cable["EA"];
  cable["rho"];  // both required in `cable`
  const CableProperties defaults = ParseCableProperties(strict, cable, CableProperties{});
  r.cables.assign(n_cables, defaults);
  // Where each cable's rho was given, for the rule on massless cables below.
  std::vector<std::string> rho_path(n_cables, cable.path() + ".rho");
  if (auto overrides = root.Optional("cable_overrides")) {
    overrides->RequireArraySize(n_cables);
    for (std::size_t i = 0; i < n_cables; ++i) {
      const JsonField entry = (*overrides)[i];
      if (entry.json().is_null()) continue;
      r.cables[i] = ParseCableProperties(strict, entry.RequireObject(), defaults);
      if (entry.Has("rho")) rho_path[i] = entry.path() + ".rho";
    }
  }
  const JsonField elements = root["elements_per_cable"];
  r.elements_per_cable = elements.Integer(1);
  if (r.elements_per_cable > lim.max_elements_per_cable) {
    elements.FailExpected("an integer in [1, " + std::to_string(lim.max_elements_per_cable) + "]");
  }
  for (std::size_t i = 0; i < n_cables; ++i) {
    // Interior nodes of a massless cable would have no inertia (a singular mass matrix).
    Require(r.cables[i].mass_per_length > 0 || r.elements_per_cable == 1, rho_path[i],
            "rho = 0 needs elements_per_cable = 1 (massless interior nodes), got " +
                std::to_string(r.elements_per_cable) + " elements");
  }
  r.mass_model = root["mass_model"].OneOf({"lumped", "consistent"}) == "lumped"
                     ? MassModel::kLumped
                     : MassModel::kConsistent;
  if (auto rayleigh = root.Optional("rayleigh")) {
    RejectUnknownKeys(strict, *rayleigh, {"alpha", "beta"});
    if (auto alpha = rayleigh->Optional("alpha")) r.rayleigh_alpha = Bounded(*alpha, lim.rayleigh_alpha);
    if (auto beta = rayleigh->Optional("beta")) r.rayleigh_beta = Bounded(*beta, lim.rayleigh_beta);
  }
  const JsonField limits = root["tension_limits"];
  RejectUnknownKeys(strict, limits, {"min", "max"});
  r.tension_min = Bounded(limits["min"], lim.tension);
  r.tension_max = Bounded(limits["max"], lim.tension);
  if (!(r.tension_max > r.tension_min)) {
    limits["max"].FailExpected("a number greater than min = " + Num(r.tension_min));
  }
  if (auto g = root.Optional("gravity")) r.gravity = Bounded(*g, lim.gravity);
  ValidateRobot(r, where);
  return r;
}

RobotDescription LoadRobotFile(const std::string& path) {
  return ParseRobotJson(detail::ReadTextFile(path), path);
}

std::string CanonicalRobotJson(const RobotDescription& r) {
  json anchors = json::array(), cables = json::array();
  for (const auto& a : r.anchors) anchors.push_back({a.x(), a.y(), a.z()});
  for (const auto& c : r.cables) cables.push_back(CableJson(c));
  const json canonical = {{"anchors", anchors},
                          {"cables", cables},
                          {"ee_mass", r.ee_mass},
                          {"elements_per_cable", r.elements_per_cable},
                          {"gravity", r.gravity},
                          {"mass_model", MassModelName(r.mass_model)},
                          {"rayleigh", {{"alpha", r.rayleigh_alpha}, {"beta", r.rayleigh_beta}}},
                          {"tension_limits", {{"min", r.tension_min}, {"max", r.tension_max}}}};
  return canonical.dump();  // std::map keys: sorted; numbers: shortest round trip
}

std::string RobotFingerprint(const RobotDescription& robot) {
  std::uint64_t hash = 14695981039346656037ull;  // FNV-1a, 64 bit
  for (const unsigned char c : CanonicalRobotJson(robot)) {
    hash ^= c;
    hash *= 1099511628211ull;
  }
  char text[32];
  std::snprintf(text, sizeof text, "fnv1a64:%016" PRIx64, hash);
  return text;
}

std::string RobotToJson(const RobotDescription& r) {
  json anchors = json::array(), overrides = json::array();
  for (const auto& a : r.anchors) anchors.push_back({a.x(), a.y(), a.z()});
  bool any_override = false;
  for (const auto& c : r.cables) {
    const bool same = c.axial_stiffness == r.cables.front().axial_stiffness &&
                      c.mass_per_length == r.cables.front().mass_per_length;
    overrides.push_back(same ? json(nullptr) : CableJson(c));
    any_override = any_override || !same;
  }
  // Ordered keys: the file reads in the documented order (format and version first).
  nlohmann::ordered_json out = {{"format", "cdpm-robot"},
                                {"version", 1},
                                {"name", r.name},
                                {"anchors", anchors},
                                {"ee_mass", r.ee_mass},
                                {"cable", CableJson(r.cables.front())},
                                {"elements_per_cable", r.elements_per_cable},
                                {"mass_model", MassModelName(r.mass_model)},
                                {"rayleigh", {{"alpha", r.rayleigh_alpha}, {"beta", r.rayleigh_beta}}},
                                {"tension_limits", {{"min", r.tension_min}, {"max", r.tension_max}}},
                                {"gravity", r.gravity}};
  if (any_override) out["cable_overrides"] = overrides;
  return out.dump(2) + "\n";
}

}  // namespace cdpm
