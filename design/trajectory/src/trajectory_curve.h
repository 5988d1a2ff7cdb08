#pragma once
// The shapes behind a Trajectory (trajectory.h), private to the trajectory layer: the interface
// every curve implements and the factory of the waypoint spline (spline_curve.cc).
#include <Eigen/Core>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cdpm/design/trajectory.h"

namespace cdpm::detail {

class TrajectoryCurve {
 public:
  TrajectoryCurve(std::string name, double duration, bool periodic)
      : name_(std::move(name)), duration_(duration), periodic_(periodic) {}
  virtual ~TrajectoryCurve() = default;
  // t within [0, duration] (the caller wraps or clamps).
  virtual TrajectoryPoint EvaluateInside(double t) const = 0;
  // The type-specific fields of the file ("type", "radius", ...).
  virtual nlohmann::json Fields() const = 0;
  // A non-periodic curve that EvaluateInside may continue after its duration (else it rests).
  virtual bool continues_after_end() const { return false; }

  const std::string& name() const { return name_; }
  double duration() const { return duration_; }
  bool periodic() const { return periodic_; }

 private:
  std::string name_;
  double duration_;
  bool periodic_;
};

// The waypoint spline of Trajectory::Waypoints; the arguments are already validated.
std::shared_ptr<const TrajectoryCurve> MakeSplineCurve(std::string name, std::vector<double> times,
                                                       std::vector<Eigen::Vector3d> points, SplineEnd end);

// A 3-vector as a JSON array [x, y, z] (the file formats' points).
inline nlohmann::json Vector3Json(const Eigen::Vector3d& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }

}  // namespace cdpm::detail
