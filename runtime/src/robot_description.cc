#include "cdpm/runtime/robot_description.h"

#include <cinttypes>
#include <cmath>
#include <cstdio>

#include "cdpm/runtime/input_error.h"
#include "json/json_field.h"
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

CableProperties ParseCableProperties(const JsonField& field, const CableProperties& defaults) {
  CableProperties c = defaults;
  if (auto ea = field.Optional("EA")) c.axial_stiffness = ea->PositiveNumber();
  if (auto rho = field.Optional("rho")) c.mass_per_length = rho->NonNegativeNumber();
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
  const int n_cables = r.num_cables();
  Require(n_cables >= 3, where + ".anchors",
          "expected at least 3 anchors, got " + std::to_string(n_cables));
  for (int i = 0; i < n_cables; ++i) {
    const std::string path = where + ".anchors[" + std::to_string(i) + "]";
    Require(r.anchors[i].allFinite(), path, "expected 3 finite numbers");
    for (int j = 0; j < i; ++j) {
      Require((r.anchors[i] - r.anchors[j]).norm() > kDuplicateAnchorDistance, path,
              "duplicates anchors[" + std::to_string(j) + "]");
    }
  }
  Require(static_cast<int>(r.cables.size()) == n_cables, where + ".cables",
          "expected " + std::to_string(n_cables) + " entries (one per anchor), got " +
              std::to_string(r.cables.size()));
  Require(std::isfinite(r.ee_mass) && r.ee_mass > 0, where + ".ee_mass",
          "expected a positive number, got " + Num(r.ee_mass));
  Require(r.elements_per_cable >= 1, where + ".elements_per_cable",
          "expected an integer >= 1, got " + std::to_string(r.elements_per_cable));
  for (int i = 0; i < n_cables; ++i) {
    const std::string path = where + ".cables[" + std::to_string(i) + "]";
    const CableProperties& c = r.cables[i];
    Require(std::isfinite(c.axial_stiffness) && c.axial_stiffness > 0, path + ".EA",
            "expected a positive number, got " + Num(c.axial_stiffness));
    Require(std::isfinite(c.mass_per_length) && c.mass_per_length >= 0, path + ".rho",
            "expected a non-negative number, got " + Num(c.mass_per_length));
    // Interior nodes of a massless cable would have no inertia (a singular mass matrix).
    Require(c.mass_per_length > 0 || r.elements_per_cable == 1, path + ".rho",
            "rho = 0 needs elements_per_cable = 1 (massless interior nodes), got " +
                std::to_string(r.elements_per_cable) + " elements");
  }
  Require(std::isfinite(r.rayleigh_alpha) && r.rayleigh_alpha >= 0, where + ".rayleigh.alpha",
          "expected a non-negative number, got " + Num(r.rayleigh_alpha));
  Require(std::isfinite(r.rayleigh_beta) && r.rayleigh_beta >= 0, where + ".rayleigh.beta",
          "expected a non-negative number, got " + Num(r.rayleigh_beta));
  Require(std::isfinite(r.tension_min) && r.tension_min >= 0, where + ".tension_limits.min",
          "expected a non-negative number, got " + Num(r.tension_min));
  Require(std::isfinite(r.tension_max) && r.tension_max > r.tension_min,
          where + ".tension_limits.max",
          "expected a number greater than min = " + Num(r.tension_min) + ", got " +
              Num(r.tension_max));
  Require(std::isfinite(r.gravity) && r.gravity >= 0, where + ".gravity",
          "expected a non-negative number, got " + Num(r.gravity));
}

RobotDescription ParseRobotJson(const std::string& json_text, const std::string& where) {
  return detail::ParseRobotJsonValue(detail::ParseJsonText(json_text, where), where);
}

RobotDescription detail::ParseRobotJsonValue(const json& document, const std::string& where) {
  const JsonField root(document, where);
  root.RequireObject();
  if (root["format"].String() != "cdpm-robot") root["format"].FailExpected("\"cdpm-robot\"");
  if (root["version"].Integer(1) != 1) root["version"].FailExpected("1 (the only version)");

  RobotDescription r;
  if (auto name = root.Optional("name")) r.name = name->String();
  const JsonField anchors = root["anchors"];
  const std::size_t n_cables = anchors.ArraySize(3);
  for (std::size_t i = 0; i < n_cables; ++i) r.anchors.emplace_back(anchors[i].Vector(3));
  r.ee_mass = root["ee_mass"].PositiveNumber();
  const JsonField cable = root["cable"];
  cable.RequireObject();
  const CableProperties defaults{cable["EA"].PositiveNumber(), cable["rho"].NonNegativeNumber()};
  r.cables.assign(n_cables, defaults);
  if (auto overrides = root.Optional("cable_overrides")) {
    overrides->RequireArraySize(n_cables);
    for (std::size_t i = 0; i < n_cables; ++i) {
      const JsonField entry = (*overrides)[i];
      if (!entry.json().is_null()) r.cables[i] = ParseCableProperties(entry.RequireObject(), defaults);
    }
  }
  r.elements_per_cable = root["elements_per_cable"].Integer(1);
  r.mass_model = root["mass_model"].OneOf({"lumped", "consistent"}) == "lumped"
                     ? MassModel::kLumped
                     : MassModel::kConsistent;
  if (auto rayleigh = root.Optional("rayleigh")) {
    rayleigh->RequireObject();
    if (auto alpha = rayleigh->Optional("alpha")) r.rayleigh_alpha = alpha->NonNegativeNumber();
    if (auto beta = rayleigh->Optional("beta")) r.rayleigh_beta = beta->NonNegativeNumber();
  }
  const JsonField limits = root["tension_limits"];
  r.tension_min = limits["min"].NonNegativeNumber();
  r.tension_max = limits["max"].PositiveNumber();
  if (auto g = root.Optional("gravity")) r.gravity = g->NonNegativeNumber();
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
