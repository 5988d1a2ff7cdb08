// The trajectory file reader (ParseTrajectoryJson, LoadTrajectoryFile; trajectory.h): the
// fields of a "cdpm-trajectory" document (positions, then the optional orientation); the
// factories check the values.
#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "cdpm/design/trajectory.h"
#include "json/json_field.h"

namespace cdpm {
namespace detail {
namespace {

void RejectUnknownFields(const JsonField& field, const std::set<std::string>& allowed) {
  for (const auto& item : field.json().items()) {
    if (allowed.count(item.key()) == 0) field.Fail("unknown field '" + item.key() + "'");
  }
}

Eigen::Vector3d Vector3(const JsonField& field) { return field.Vector(3); }

// A number of any value: the factories check the range and say it.
double AnyNumber(const JsonField& field) {
  if (!field.json().is_number()) field.FailExpected("a finite number");
  return field.json().get<double>();
}

// A "waypoints" array of {"t": seconds, <value_key>: [x, y, z]} into *times and *values.
void ReadWaypoints(const JsonField& list, const char* value_key, std::vector<double>* times,
                   std::vector<Eigen::Vector3d>* values) {
  const std::size_t count = list.ArraySize();
  if (count > kTrajectoryLimits.max_waypoints) {
    list.Fail(std::to_string(count) + " waypoints, more than the limit of " +
              std::to_string(kTrajectoryLimits.max_waypoints));
  }
  times->resize(count);
  values->resize(count);
  for (std::size_t k = 0; k < count; ++k) {
    const JsonField entry = list[k];
    entry.RequireObject();
    RejectUnknownFields(entry, {"t", value_key});
    (*times)[k] = AnyNumber(entry["t"]);
    (*values)[k] = Vector3(entry[value_key]);
  }
}

SplineEnd EndCondition(const JsonField& field) {
  const std::string s = field.OneOf({"clamped", "natural", "periodic", "rest"});
  if (s == "rest") return SplineEnd::kRest;
  return s == "natural" ? SplineEnd::kNatural : s == "periodic" ? SplineEnd::kPeriodic : SplineEnd::kClamped;
}

// The optional "orientation" object (docs/trajectory-format.md) applied to the parsed positions.
Trajectory WithOrientation(const JsonField& root, const Trajectory& trajectory, const std::string& where) {
  const auto orientation = root.Optional("orientation");
  if (!orientation) return trajectory;
  orientation->RequireObject();
  RejectUnknownFields(*orientation, {"rotation_vector", "waypoints", "end_condition"});
  const auto constant = orientation->Optional("rotation_vector");
  const auto list = orientation->Optional("waypoints");
  if (constant.has_value() == list.has_value()) {
    orientation->Fail(std::string("expected either \"rotation_vector\" (constant) or \"waypoints\", got ") +
                      (constant ? "both" : "neither"));
  }
  if (constant) {
    if (orientation->Optional("end_condition")) {
      orientation->Fail("\"end_condition\" belongs to orientation waypoints, not to a constant orientation");
    }
    return trajectory.WithConstantOrientation(Vector3(*constant), where);
  }
  SplineEnd end = SplineEnd::kClamped;
  if (auto e = orientation->Optional("end_condition")) end = EndCondition(*e);
  std::vector<double> times;
  std::vector<Eigen::Vector3d> rotations;
  ReadWaypoints(*list, "rotation_vector", &times, &rotations);
  return trajectory.WithOrientationWaypoints(std::move(times), std::move(rotations), end, where);
}

// The positions: the common fields and the type's.
Trajectory ParsePositions(const JsonField& root, const std::string& where) {
  if (root["format"].String() != "cdpm-trajectory") root["format"].FailExpected("\"cdpm-trajectory\"");
  if (root["version"].Integer(1) != 1) root["version"].FailExpected("1 (the only version)");
  const std::string type = root["type"].OneOf({"circle", "line", "waypoints", "hold"});
  std::string name = type;
  if (auto n = root.Optional("name")) name = n->String();
  const std::set<std::string> common = {"format", "version", "name", "type", "orientation"};
  auto allow = [&](std::set<std::string> fields) {
    fields.insert(common.begin(), common.end());
    RejectUnknownFields(root, fields);
  };
  if (type == "circle") {
    allow({"center", "radius", "period", "phase", "ramp_time"});
    const auto phase = root.Optional("phase");
    if (const auto ramp = root.Optional("ramp_time")) {
      return Trajectory::RampedCircle(Vector3(root["center"]), AnyNumber(root["radius"]),
                                      AnyNumber(root["period"]),
                                      phase ? AnyNumber(*phase) : 0.0, AnyNumber(*ramp),
                                      name, where);
    }
    return Trajectory::Circle(Vector3(root["center"]), AnyNumber(root["radius"]),
                              AnyNumber(root["period"]),
                              phase ? AnyNumber(*phase) : 0.0, name, where);
  }
  if (type == "line") {
    allow({"start", "end", "duration"});
    return Trajectory::Line(Vector3(root["start"]), Vector3(root["end"]),
                            AnyNumber(root["duration"]), name, where);
  }
  if (type == "hold") {
    allow({"position", "duration"});
    return Trajectory::Hold(Vector3(root["position"]), AnyNumber(root["duration"]),
                            name, where);
  }
  allow({"waypoints", "end_condition"});
  SplineEnd end = SplineEnd::kClamped;
  if (auto e = root.Optional("end_condition")) end = EndCondition(*e);
  std::vector<double> times;
  std::vector<Eigen::Vector3d> points;
  ReadWaypoints(root["waypoints"], "p", &times, &points);
  return Trajectory::Waypoints(std::move(times), std::move(points), end, name, where);
}

}  // namespace
}  // namespace detail

Trajectory ParseTrajectoryJson(const std::string& json_text, const std::string& where) {
  const nlohmann::json document = detail::ParseJsonText(json_text, where);
  const detail::JsonField root(document, where);
  root.RequireObject();
  return detail::WithOrientation(root, detail::ParsePositions(root, where), where);
}

Trajectory LoadTrajectoryFile(const std::string& path) {
  return ParseTrajectoryJson(detail::ReadTextFile(path), path);
}

}  // namespace cdpm
