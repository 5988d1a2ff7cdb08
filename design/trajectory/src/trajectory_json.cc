// The trajectory file reader (ParseTrajectoryJson, LoadTrajectoryFile; trajectory.h): the
// fields of a "cdpm-trajectory" document; the factories check the values.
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

}  // namespace
}  // namespace detail

Trajectory ParseTrajectoryJson(const std::string& json_text, const std::string& where) {
  using detail::JsonField;
  const nlohmann::json document = detail::ParseJsonText(json_text, where);
  const JsonField root(document, where);
  root.RequireObject();
  if (root["format"].String() != "cdpm-trajectory") root["format"].FailExpected("\"cdpm-trajectory\"");
  if (root["version"].Integer(1) != 1) root["version"].FailExpected("1 (the only version)");
  const std::string type = root["type"].OneOf({"circle", "line", "waypoints", "hold"});
  std::string name = type;
  if (auto n = root.Optional("name")) name = n->String();
  const std::set<std::string> common = {"format", "version", "name", "type"};
  auto allow = [&](std::set<std::string> fields) {
    fields.insert(common.begin(), common.end());
    detail::RejectUnknownFields(root, fields);
  };
  if (type == "circle") {
    allow({"center", "radius", "period", "phase", "ramp_time"});
    const auto phase = root.Optional("phase");
    if (const auto ramp = root.Optional("ramp_time")) {
      return Trajectory::RampedCircle(detail::Vector3(root["center"]), detail::AnyNumber(root["radius"]),
                                      detail::AnyNumber(root["period"]),
                                      phase ? detail::AnyNumber(*phase) : 0.0, detail::AnyNumber(*ramp),
                                      name, where);
    }
    return Trajectory::Circle(detail::Vector3(root["center"]), detail::AnyNumber(root["radius"]),
                              detail::AnyNumber(root["period"]),
                              phase ? detail::AnyNumber(*phase) : 0.0, name, where);
  }
  if (type == "line") {
    allow({"start", "end", "duration"});
    return Trajectory::Line(detail::Vector3(root["start"]), detail::Vector3(root["end"]),
                            detail::AnyNumber(root["duration"]), name, where);
  }
  if (type == "hold") {
    allow({"position", "duration"});
    return Trajectory::Hold(detail::Vector3(root["position"]), detail::AnyNumber(root["duration"]),
                            name, where);
  }
  allow({"waypoints", "end_condition"});
  SplineEnd end = SplineEnd::kClamped;
  if (auto e = root.Optional("end_condition")) {
    const std::string s = e->OneOf({"clamped", "natural", "periodic"});
    end = s == "natural" ? SplineEnd::kNatural : s == "periodic" ? SplineEnd::kPeriodic : SplineEnd::kClamped;
  }
  const JsonField list = root["waypoints"];
  const std::size_t count = list.ArraySize();
  if (count > kTrajectoryLimits.max_waypoints) {
    list.Fail(std::to_string(count) + " waypoints, more than the limit of " +
              std::to_string(kTrajectoryLimits.max_waypoints));
  }
  std::vector<double> times(count);
  std::vector<Eigen::Vector3d> points(count);
  for (std::size_t k = 0; k < count; ++k) {
    const JsonField entry = list[k];
    entry.RequireObject();
    detail::RejectUnknownFields(entry, {"t", "p"});
    times[k] = detail::AnyNumber(entry["t"]);
    points[k] = detail::Vector3(entry["p"]);
  }
  return Trajectory::Waypoints(std::move(times), std::move(points), end, name, where);
}

Trajectory LoadTrajectoryFile(const std::string& path) {
  return ParseTrajectoryJson(detail::ReadTextFile(path), path);
}

}  // namespace cdpm
