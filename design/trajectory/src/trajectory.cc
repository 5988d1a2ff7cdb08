#include "cdpm/design/trajectory.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "cdpm/runtime/demand.h"
#include "cdpm/runtime/input_error.h"
#include "json/json_field.h"
#include "orientation_curve.h"
#include "trajectory_curve.h"

namespace cdpm {
namespace detail {

namespace {

using nlohmann::json;

[[noreturn]] void Fail(const std::string& where, const std::string& message) {
  throw InputError(where + ": " + message);
}

std::string Num(double x) { return ShortestDouble(x); }

const TrajectoryLimits& kLim = kTrajectoryLimits;

void RequireFinite(const Eigen::Vector3d& v, const std::string& where) {
  if (!(v.allFinite() && v.cwiseAbs().maxCoeff() <= kLim.max_coordinate)) {
    Fail(where, "expected 3 numbers in [" + Num(-kLim.max_coordinate) + ", " +
                    Num(kLim.max_coordinate) + "] m, got (" + Num(v.x()) + ", " + Num(v.y()) +
                    ", " + Num(v.z()) + ")");
  }
}

void RequireInRange(double x, double min, double max, const char* unit, const std::string& where) {
  if (!(std::isfinite(x) && x >= min && x <= max)) {
    Fail(where, "expected a number in [" + Num(min) + ", " + Num(max) + "] " + unit + ", got " + Num(x));
  }
}

void RequireDuration(double x, const std::string& where) {
  RequireInRange(x, kLim.min_duration, kLim.max_duration, "s", where);
}

class CircleCurve final : public TrajectoryCurve {
 public:
  // ramp_time = 0: the periodic circle; > 0: the smooth start of Trajectory::RampedCircle.
  CircleCurve(std::string name, const Eigen::Vector3d& center, double radius, double period,
              double phase, double ramp_time = 0.0)
      : TrajectoryCurve(std::move(name), period + ramp_time, ramp_time == 0.0),
        center_(center), radius_(radius), phase_(phase), omega_(2.0 * M_PI / period),
        period_(period), ramp_time_(ramp_time) {}

  TrajectoryPoint EvaluateInside(double t) const override {
    if (ramp_time_ > 0.0) return EvaluateRamped(t);
    const double theta = omega_ * t + phase_;
    const Eigen::Vector3d radial(std::cos(theta), std::sin(theta), 0.0);
    const Eigen::Vector3d tangent(-std::sin(theta), std::cos(theta), 0.0);
    TrajectoryPoint point;
    point.position = center_ + radius_ * radial;
    point.velocity = radius_ * omega_ * tangent;
    point.acceleration = -radius_ * omega_ * omega_ * radial;
    return point;
  }

  json Fields() const override {
    json fields = {{"type", "circle"}, {"center", Vector3Json(center_)}, {"radius", radius_},
                   {"period", period_}, {"phase", phase_}};
    if (ramp_time_ > 0.0) fields["ramp_time"] = ramp_time_;
    return fields;
  }

  bool continues_after_end() const override { return ramp_time_ > 0.0; }

 private:
  // θ(t) of Trajectory::RampedCircle (trajectory.h): the rate ω (3τ² − 2τ³) during the ramp.
  TrajectoryPoint EvaluateRamped(double t) const {
    double theta, rate, rate_dot;
    if (t < ramp_time_) {
      const double tau = t / ramp_time_;
      theta = phase_ + omega_ * ramp_time_ * tau * tau * tau * (1.0 - 0.5 * tau);
      rate = omega_ * tau * tau * (3.0 - 2.0 * tau);
      rate_dot = omega_ * 6.0 * tau * (1.0 - tau) / ramp_time_;
    } else {
      theta = phase_ + omega_ * (t - 0.5 * ramp_time_);
      rate = omega_;
      rate_dot = 0.0;
    }
    const Eigen::Vector3d radial(std::cos(theta), std::sin(theta), 0.0);
    const Eigen::Vector3d tangent(-std::sin(theta), std::cos(theta), 0.0);
    TrajectoryPoint point;
    point.position = center_ + radius_ * radial;
    point.velocity = radius_ * rate * tangent;
    point.acceleration = radius_ * (rate_dot * tangent - rate * rate * radial);
    return point;
  }

  Eigen::Vector3d center_;
  double radius_, phase_, omega_, period_, ramp_time_;
};

class HoldCurve final : public TrajectoryCurve {
 public:
  HoldCurve(std::string name, const Eigen::Vector3d& position, double duration)
      : TrajectoryCurve(std::move(name), duration, false), position_(position) {}

  TrajectoryPoint EvaluateInside(double) const override {
    TrajectoryPoint point;
    point.position = position_;
    return point;
  }

  json Fields() const override {
    return {{"type", "hold"}, {"position", Vector3Json(position_)}, {"duration", duration()}};
  }

 private:
  Eigen::Vector3d position_;
};

class LineCurve final : public TrajectoryCurve {
 public:
  LineCurve(std::string name, const Eigen::Vector3d& start, const Eigen::Vector3d& end,
            double duration)
      : TrajectoryCurve(std::move(name), duration, false), start_(start), end_(end) {}

  TrajectoryPoint EvaluateInside(double t) const override {
    // Quintic rest-to-rest law s(τ) = 10τ³ − 15τ⁴ + 6τ⁵.
    const double d = duration();
    const double tau = t / d;
    const double tau2 = tau * tau;
    const double s = tau2 * tau * (10.0 + tau * (-15.0 + 6.0 * tau));
    const double ds = tau2 * (30.0 + tau * (-60.0 + 30.0 * tau)) / d;
    const double dds = tau * (60.0 + tau * (-180.0 + 120.0 * tau)) / (d * d);
    const Eigen::Vector3d delta = end_ - start_;
    TrajectoryPoint point;
    point.position = start_ + s * delta;
    point.velocity = ds * delta;
    point.acceleration = dds * delta;
    return point;
  }

  json Fields() const override {
    return {{"type", "line"}, {"start", Vector3Json(start_)}, {"end", Vector3Json(end_)},
            {"duration", duration()}};
  }

 private:
  Eigen::Vector3d start_, end_;
};

}  // namespace
}  // namespace detail

Trajectory::Trajectory(std::shared_ptr<const detail::TrajectoryCurve> curve)
    : curve_(std::move(curve)) {}

Trajectory Trajectory::Circle(const Eigen::Vector3d& center, double radius, double period,
                              double phase, std::string name, const std::string& where) {
  detail::RequireFinite(center, where + ".center");
  detail::RequireInRange(radius, detail::kLim.min_radius, detail::kLim.max_coordinate, "m",
                         where + ".radius");
  detail::RequireDuration(period, where + ".period");
  detail::RequireInRange(phase, -detail::kLim.max_phase, detail::kLim.max_phase, "rad", where + ".phase");
  return Trajectory(
      std::make_shared<detail::CircleCurve>(std::move(name), center, radius, period, phase));
}

Trajectory Trajectory::RampedCircle(const Eigen::Vector3d& center, double radius, double period,
                                    double phase, double ramp_time, std::string name,
                                    const std::string& where) {
  detail::RequireFinite(center, where + ".center");
  detail::RequireInRange(radius, detail::kLim.min_radius, detail::kLim.max_coordinate, "m",
                         where + ".radius");
  detail::RequireDuration(period, where + ".period");
  detail::RequireInRange(phase, -detail::kLim.max_phase, detail::kLim.max_phase, "rad", where + ".phase");
  detail::RequireDuration(ramp_time, where + ".ramp_time");
  return Trajectory(std::make_shared<detail::CircleCurve>(std::move(name), center, radius, period,
                                                          phase, ramp_time));
}

Trajectory Trajectory::Hold(const Eigen::Vector3d& position, double duration, std::string name,
                            const std::string& where) {
  detail::RequireFinite(position, where + ".position");
  detail::RequireDuration(duration, where + ".duration");
  return Trajectory(std::make_shared<detail::HoldCurve>(std::move(name), position, duration));
}

Trajectory Trajectory::Line(const Eigen::Vector3d& start, const Eigen::Vector3d& end,
                            double duration, std::string name, const std::string& where) {
  detail::RequireFinite(start, where + ".start");
  detail::RequireFinite(end, where + ".end");
  detail::RequireDuration(duration, where + ".duration");
  return Trajectory(std::make_shared<detail::LineCurve>(std::move(name), start, end, duration));
}

Trajectory Trajectory::Waypoints(std::vector<double> times, std::vector<Eigen::Vector3d> points,
                                 SplineEnd end, std::string name, const std::string& where) {
  const std::string path = where + ".waypoints";
  const std::size_t min_points = end == SplineEnd::kPeriodic ? 3 : 2;
  if (times.size() != points.size()) {
    detail::Fail(path, std::to_string(times.size()) + " times for " +
                           std::to_string(points.size()) + " points");
  }
  if (points.size() > detail::kLim.max_waypoints) {
    detail::Fail(path, std::to_string(points.size()) + " waypoints, more than the limit of " +
                           std::to_string(detail::kLim.max_waypoints));
  }
  if (points.size() < min_points) {
    detail::Fail(path, "expected at least " + std::to_string(min_points) + " waypoints for a " +
                           SplineEndName(end) + " spline, got " + std::to_string(points.size()));
  }
  for (std::size_t k = 0; k < points.size(); ++k) {
    const std::string entry = path + "[" + std::to_string(k) + "]";
    if (!std::isfinite(times[k])) detail::Fail(entry + ".t", "expected a finite number");
    detail::RequireFinite(points[k], entry + ".p");
    if (k == 0 && times[k] != 0.0) {
      detail::Fail(entry + ".t", "the first waypoint must be at t = 0, got " + detail::Num(times[k]));
    }
    if (k > 0 && !(times[k] > times[k - 1])) {
      detail::Fail(entry + ".t", "times must increase strictly, got " + detail::Num(times[k]) +
                                     " after " + detail::Num(times[k - 1]));
    }
    if (k > 0 && !(times[k] - times[k - 1] >= detail::kLim.min_time_step)) {
      detail::Fail(entry + ".t", "at least " + detail::Num(detail::kLim.min_time_step) +
                                     " s after the previous waypoint, got " + detail::Num(times[k]) +
                                     " after " + detail::Num(times[k - 1]));
    }
  }
  detail::RequireDuration(times.back(), path + "[" + std::to_string(times.size() - 1) + "].t");
  if (end == SplineEnd::kPeriodic && points.back() != points.front()) {
    detail::Fail(path + "[" + std::to_string(points.size() - 1) + "].p",
                 "a periodic spline must end at its first waypoint");
  }
  return Trajectory(detail::MakeSplineCurve(std::move(name), std::move(times), std::move(points), end));
}

double Trajectory::duration() const { return curve_->duration(); }
bool Trajectory::periodic() const { return curve_->periodic(); }
const std::string& Trajectory::name() const { return curve_->name(); }
std::string Trajectory::type() const { return curve_->Fields()["type"].get<std::string>(); }

TrajectoryPoint Trajectory::Evaluate(double t) const {
  const double d = curve_->duration();
  if (curve_->periodic()) {
    double wrapped = t - std::floor(t / d) * d;
    if (!(wrapped < d)) wrapped = 0.0;  // rounding of floor for t just below a multiple of d
    return curve_->EvaluateInside(wrapped);
  }
  if (t > d && curve_->continues_after_end()) return curve_->EvaluateInside(t);
  if (t < 0.0 || t > d) {  // at rest outside the interval
    TrajectoryPoint rest;
    rest.position = curve_->EvaluateInside(t < 0.0 ? 0.0 : d).position;
    return rest;
  }
  return curve_->EvaluateInside(t);
}

std::string Trajectory::ToJson() const {
  nlohmann::json document = {{"format", "cdpm-trajectory"}, {"version", 1}, {"name", name()}};
  document.update(curve_->Fields());
  if (orientation_) document["orientation"] = orientation_->Fields();
  return document.dump(2) + "\n";
}

Trajectory PaperCircle() {
  return Trajectory::Circle(Eigen::Vector3d::Zero(), 1.0, 10.0, 0.0, "paper-circle");
}

const char* SplineEndName(SplineEnd end) {
  switch (end) {
    case SplineEnd::kClamped: return "clamped";
    case SplineEnd::kNatural: return "natural";
    case SplineEnd::kPeriodic: return "periodic";
    case SplineEnd::kRest: return "rest";
  }
  return "?";
}

}  // namespace cdpm
