#include "cdpm/runtime/robot_description.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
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
constexpr double kCoincidentAttachmentDistance = 1e-6;  // [m]
constexpr double kInertiaSymmetryTolerance = 1e-12;     // relative to max |I_jk|
constexpr double kStructureRankTolerance = 1e-9;        // sigma_min / sigma_max of scaled W
constexpr const char* kPlatformsNotHere = "rigid platforms are not supported here in this version (point-mass robots only)";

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

std::string TripleText(const Eigen::Vector3d& v) {
  return "(" + Num(v.x()) + ", " + Num(v.y()) + ", " + Num(v.z()) + ")";
}

json Vector3Json(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

json PlatformJson(const RigidPlatform& p) {
  json inertia = json::array(), attachments = json::array();
  for (int r = 0; r < 3; ++r) inertia.push_back(Vector3Json(p.inertia.row(r).transpose()));
  for (const auto& b : p.attachments) attachments.push_back(Vector3Json(b));
  return json{{"attachments", attachments}, {"inertia", inertia},
              {"orientation", Vector3Json(p.orientation)}};
}

void ValidatePlatform(const RobotDescription& r, const std::string& where) {
  const RobotLimits& lim = kRobotLimits;
  const RigidPlatform& p = *r.platform;
  const std::string path = where + ".platform";
  const int n_cables = r.num_cables();
  Require(static_cast<int>(p.attachments.size()) == n_cables, path + ".attachments",
          "expected " + std::to_string(n_cables) + " entries (one per anchor), got " +
              std::to_string(p.attachments.size()));
  for (int i = 0; i < n_cables; ++i) {
    const std::string at = path + ".attachments[" + std::to_string(i) + "]";
    for (int k = 0; k < 3; ++k) {
      Require(InRange(p.attachments[i][k], lim.attachment_coordinate), at,
              "expected 3 numbers " + RangeText(lim.attachment_coordinate) + ", got " +
                  Num(p.attachments[i][k]));
    }
  }
  const std::string inertia = path + ".inertia";
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) {
      Require(InRange(p.inertia(a, b), lim.inertia),
              inertia + "[" + std::to_string(a) + "][" + std::to_string(b) + "]",
              "expected a number " + RangeText(lim.inertia) + ", got " + Num(p.inertia(a, b)));
    }
  }
  const double scale = p.inertia.cwiseAbs().maxCoeff();
  for (int a = 0; a < 3; ++a) {
    for (int b = a + 1; b < 3; ++b) {
      Require(std::abs(p.inertia(a, b) - p.inertia(b, a)) <= kInertiaSymmetryTolerance * scale, inertia,
              "expected a symmetric matrix, got [" + std::to_string(a) + "][" + std::to_string(b) +
                  "] = " + Num(p.inertia(a, b)) + " but [" + std::to_string(b) + "][" +
                  std::to_string(a) + "] = " + Num(p.inertia(b, a)));
    }
  }
  const Eigen::Vector3d moments =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(p.inertia, Eigen::EigenvaluesOnly).eigenvalues();
  Require(moments.minCoeff() > 0.0, inertia,
          "expected a positive definite matrix, got eigenvalues " + TripleText(moments) + " kg m^2");
  // A rigid body's principal moments satisfy the triangle inequality I_3 <= I_1 + I_2.
  Require(moments[2] <= (moments[0] + moments[1]) * (1.0 + 1e-9), inertia,
          "expected the inertia of a rigid body (each principal moment at most the sum of the "
          "two others), got principal moments " + TripleText(moments) + " kg m^2");
  Require(p.orientation.allFinite() && p.orientation.norm() <= lim.max_orientation_angle,
          path + ".orientation",
          "expected a rotation vector of angle <= " + Num(lim.max_orientation_angle) + " rad, got " +
              TripleText(p.orientation));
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
  RequireInRange(r.ee_mass, lim.ee_mass, where + (r.platform ? ".platform.mass" : ".ee_mass"));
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
  if (r.platform) ValidatePlatform(r, where);
}

Eigen::Matrix3d RotationFromVector(const Eigen::Vector3d& v) {
  const double angle = v.norm();
  if (angle == 0.0) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, v / angle).toRotationMatrix();
}

Eigen::Vector3d NominalPlatformPosition(const RobotDescription& r) {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& a : r.anchors) centroid += a;
  centroid /= std::max(1, r.num_cables());
  double spread = 0.0;
  for (const auto& a : r.anchors) spread += (a - centroid).head<2>().norm();
  spread /= std::max(1, r.num_cables());
  return centroid - Eigen::Vector3d(0.0, 0.0, 0.5 * spread);
}

void ValidatePlatformStructure(const RobotDescription& r, const std::string& where) {
  if (!r.platform) return;
  const int n_cables = r.num_cables();
  Require(n_cables >= kRobotLimits.min_platform_cables, where + ".anchors",
          "a rigid platform needs at least " + std::to_string(kRobotLimits.min_platform_cables) +
              " cables (rank W = 6, docs/model.md §9), got " + std::to_string(n_cables));
  for (int i = 0; i < n_cables; ++i) {
    for (int j = 0; j < i; ++j) {
      Require((r.platform->attachments[i] - r.platform->attachments[j]).norm() >
                  kCoincidentAttachmentDistance,
              where + ".platform.attachments[" + std::to_string(i) + "]",
              "coincides with attachments[" + std::to_string(j) + "] (closer than " +
                  Num(kCoincidentAttachmentDistance) + " m): every cable needs its own point");
    }
  }
  // W (docs/model.md §9), column i = [u_i; r_i x u_i / rho], rho = max |b_i| so both halves
  // are of order one and the rank test is scale free.
  const RigidPlatform& p = *r.platform;
  const Eigen::Vector3d position = NominalPlatformPosition(r);
  const Eigen::Matrix3d R = RotationFromVector(p.orientation);
  double rho = 0.0;
  for (const auto& b : p.attachments) rho = std::max(rho, b.norm());
  Eigen::MatrixXd W(6, n_cables);
  for (int i = 0; i < n_cables; ++i) {
    const Eigen::Vector3d lever = R * p.attachments[i];
    const Eigen::Vector3d d = r.anchors[i] - (position + lever);
    const Eigen::Vector3d u = d.norm() > 0 ? Eigen::Vector3d(d / d.norm()) : Eigen::Vector3d::Zero();
    W.col(i) << u, (rho > 0 ? Eigen::Vector3d(lever.cross(u) / rho) : Eigen::Vector3d::Zero());
  }
  const Eigen::VectorXd sigma = Eigen::JacobiSVD<Eigen::MatrixXd>(W).singularValues();
  int rank = 0;
  for (int k = 0; k < sigma.size(); ++k) rank += sigma[k] > kStructureRankTolerance * sigma[0] ? 1 : 0;
  Require(rank == 6, where + ".platform.attachments",
          "the structure matrix W has rank " + std::to_string(rank) + " < 6 at the nominal pose (G at " +
              TripleText(position) + " m, orientation " + TripleText(p.orientation) +
              " rad): the cable lines cannot balance every wrench (lines through one point or "
              "meeting one line, docs/model.md §9)");
}

RobotDescription ParseRobotJson(const std::string& json_text, const std::string& where) {
  return detail::ParseRobotJsonValue(detail::ParseJsonText(json_text, where), where,
                                     /*reject_unknown_keys=*/true, /*allow_platform=*/true);
}

namespace {

Eigen::Vector3d BoundedTriple(const JsonField& field, const RobotLimit& limit) {
  field.RequireArraySize(3);
  Eigen::Vector3d v;
  for (std::size_t k = 0; k < 3; ++k) v[k] = Bounded(field[k], limit);
  return v;
}

RigidPlatform ParsePlatform(bool strict, const JsonField& field, std::size_t n_cables,
                            double* mass) {
  const RobotLimits& lim = kRobotLimits;
  RejectUnknownKeys(strict, field, {"mass", "inertia", "attachments", "orientation"});
  RigidPlatform p;
  *mass = Bounded(field["mass"], lim.ee_mass);
  const JsonField inertia = field["inertia"];
  inertia.RequireArraySize(3);
  for (std::size_t r = 0; r < 3; ++r) p.inertia.row(r) = BoundedTriple(inertia[r], lim.inertia).transpose();
  const JsonField attachments = field["attachments"];
  attachments.RequireArraySize(n_cables);
  for (std::size_t i = 0; i < n_cables; ++i) {
    p.attachments.push_back(BoundedTriple(attachments[i], lim.attachment_coordinate));
  }
  if (auto orientation = field.Optional("orientation")) {
    p.orientation = BoundedTriple(*orientation, RobotLimit{-lim.max_orientation_angle,
                                                           lim.max_orientation_angle, "rad"});
  }
  return p;
}

}  // namespace

RobotDescription detail::ParseRobotJsonValue(const json& document, const std::string& where,
                                             bool reject_unknown_keys, bool allow_platform) {
  const RobotLimits& lim = kRobotLimits;
  const JsonField root(document, where);
  const bool strict = reject_unknown_keys;
  RejectUnknownKeys(strict, root, {"format", "version", "name", "anchors", "ee_mass", "platform",
                           "cable", "cable_overrides", "elements_per_cable", "mass_model",
                           "rayleigh", "tension_limits", "gravity"});
  if (root["format"].String() != "cdpm-robot") root["format"].FailExpected("\"cdpm-robot\"");
  const int version = root["version"].Integer(1);
  if (version != 1 && version != 2) {
    root["version"].FailExpected("1 (point-mass EE) or 2 (rigid platform)");
  }
  if (version == 1 && root.Has("platform")) {
    root["platform"].Fail("a version-1 robot has a point-mass EE (ee_mass); a platform needs \"version\": 2");
  }
  if (version == 2 && root.Has("ee_mass")) {
    root["ee_mass"].Fail("a version-2 robot gives its mass as platform.mass");
  }
  if (version == 2 && !allow_platform) root["platform"].Fail(kPlatformsNotHere);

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
  if (version == 1) {
    r.ee_mass = Bounded(root["ee_mass"], lim.ee_mass);
  } else {
    r.platform = ParsePlatform(strict, root["platform"], n_cables, &r.ee_mass);
  }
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
  ValidatePlatformStructure(r, where);
  return r;
}

RobotDescription LoadRobotFile(const std::string& path) {
  return ParseRobotJson(detail::ReadTextFile(path), path);
}

std::string CanonicalRobotJson(const RobotDescription& r) {
  json anchors = json::array(), cables = json::array();
  for (const auto& a : r.anchors) anchors.push_back({a.x(), a.y(), a.z()});
  for (const auto& c : r.cables) cables.push_back(CableJson(c));
  json canonical = {{"anchors", anchors},
                    {"cables", cables},
                    {"ee_mass", r.ee_mass},
                    {"elements_per_cable", r.elements_per_cable},
                    {"gravity", r.gravity},
                    {"mass_model", MassModelName(r.mass_model)},
                    {"rayleigh", {{"alpha", r.rayleigh_alpha}, {"beta", r.rayleigh_beta}}},
                    {"tension_limits", {{"min", r.tension_min}, {"max", r.tension_max}}}};
  // Point-mass robots keep their version-1 text (and fingerprint) unchanged.
  if (r.platform) canonical["platform"] = PlatformJson(*r.platform);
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
                                {"version", r.platform ? 2 : 1},
                                {"name", r.name},
                                {"anchors", anchors}};
  if (r.platform) {
    const json platform = PlatformJson(*r.platform);
    out["platform"] = {{"mass", r.ee_mass},
                       {"inertia", platform["inertia"]},
                       {"attachments", platform["attachments"]},
                       {"orientation", platform["orientation"]}};
  } else {
    out["ee_mass"] = r.ee_mass;
  }
  const nlohmann::ordered_json rest = {{"cable", CableJson(r.cables.front())},
                                {"elements_per_cable", r.elements_per_cable},
                                {"mass_model", MassModelName(r.mass_model)},
                                {"rayleigh", {{"alpha", r.rayleigh_alpha}, {"beta", r.rayleigh_beta}}},
                                {"tension_limits", {{"min", r.tension_min}, {"max", r.tension_max}}},
                                {"gravity", r.gravity}};
  for (const auto& item : rest.items()) out[item.key()] = item.value();
  if (any_override) out["cable_overrides"] = overrides;
  return out.dump(2) + "\n";
}

}  // namespace cdpm
