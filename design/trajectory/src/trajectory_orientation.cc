// The orientation of a trajectory (trajectory.h, docs/trajectory-format.md "orientation"): the
// rotation vector, constant or through waypoints by the C² position spline, mapped to R, ω and α
// through the exponential of SO(3) and its left Jacobian.
#include <Eigen/Geometry>
#include <cmath>
#include <memory>
#include <string>

#include "cdpm/runtime/input_error.h"
#include "cdpm/runtime/robot_description.h"
#include "json/json_field.h"
#include "orientation_curve.h"
#include "trajectory_curve.h"

namespace cdpm {
namespace {

// a(θ) = (1 − cos θ)/θ², b(θ) = (θ − sin θ)/θ³ and a'(θ)/θ, b'(θ)/θ: closed forms, or their
// Taylor series below θ = 0.5 where the closed forms cancel (8 terms: truncation < 1e-15).
struct JacobianCoefficients {
  double a, b, a_prime_over_theta, b_prime_over_theta;
};

JacobianCoefficients Coefficients(double theta) {
  JacobianCoefficients c{};
  if (theta >= 0.5) {
    const double s = std::sin(theta), cs = std::cos(theta), t2 = theta * theta;
    c.a = (1.0 - cs) / t2;
    c.b = (theta - s) / (t2 * theta);
    c.a_prime_over_theta = (theta * s - 2.0 * (1.0 - cs)) / (t2 * t2);
    c.b_prime_over_theta = (theta * (1.0 - cs) - 3.0 * (theta - s)) / (t2 * t2 * theta);
    return c;
  }
  // a = Σ (−1)^k θ^{2k}/(2k+2)!, b = Σ (−1)^k θ^{2k}/(2k+3)!; their derivatives over θ term by term.
  const double t2 = theta * theta;
  double power = 1.0, fa = 2.0, fb = 6.0;  // θ^{2k}, (2k+2)!, (2k+3)!
  for (int k = 0; k < 8; ++k) {
    const double sign = k % 2 ? -1.0 : 1.0;
    c.a += sign * power / fa;
    c.b += sign * power / fb;
    // d/dθ θ^{2k+2}/θ = (2k+2) θ^{2k}: the (k+1)-th term's derivative over θ.
    fa *= (2 * k + 3) * (2 * k + 4);
    fb *= (2 * k + 4) * (2 * k + 5);
    c.a_prime_over_theta -= sign * (2 * k + 2) * power / fa;
    c.b_prime_over_theta -= sign * (2 * k + 2) * power / fb;
    power *= t2;
  }
  return c;
}

Eigen::Matrix3d Cross(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

std::string Num(double x) { return detail::ShortestDouble(x); }

// |φ| <= π, or InputError naming `where`.
void RequireRotationVector(const Eigen::Vector3d& phi, const std::string& where) {
  if (!(phi.allFinite() && phi.norm() <= M_PI)) {
    throw InputError(where + ": expected a rotation vector of angle <= " + Num(M_PI) + " rad, got (" +
                     Num(phi.x()) + ", " + Num(phi.y()) + ", " + Num(phi.z()) + ")");
  }
}

}  // namespace

Eigen::Matrix3d LeftJacobianSo3(const Eigen::Vector3d& phi, const Eigen::Vector3d& phi_dot,
                                Eigen::Vector3d* derivative) {
  const JacobianCoefficients c = Coefficients(phi.norm());
  const Eigen::Matrix3d K = Cross(phi);
  if (derivative) {
    // J̇ φ̇ = ȧ φ×φ̇ + ḃ φ×(φ×φ̇) + b φ̇×(φ×φ̇) ([φ̇]× φ̇ = 0), ȧ = (a'/θ)(φ·φ̇).
    const Eigen::Vector3d w = phi.cross(phi_dot);
    const double rate = phi.dot(phi_dot);
    *derivative = c.a_prime_over_theta * rate * w + c.b_prime_over_theta * rate * phi.cross(w) +
                  c.b * phi_dot.cross(w);
  }
  return Eigen::Matrix3d::Identity() + c.a * K + c.b * K * K;
}

namespace detail {

OrientationPoint OrientationCurve::Evaluate(double t) const {
  OrientationPoint o;
  if (!spline_) {
    o.rotation_vector = constant_;
    o.rotation = RotationFromVector(constant_);
    return o;
  }
  const TrajectoryPoint q = spline_->Evaluate(t);  // φ, φ̇, φ̈ (wrapped or at rest outside)
  Eigen::Vector3d j_dot;
  const Eigen::Matrix3d J = LeftJacobianSo3(q.position, q.velocity, &j_dot);
  o.rotation_vector = q.position;
  o.rotation = RotationFromVector(q.position);
  o.angular_velocity = J * q.velocity;
  o.angular_acceleration = J * q.acceleration + j_dot;
  return o;
}

nlohmann::json OrientationCurve::Fields() const {
  if (!spline_) return {{"rotation_vector", Vector3Json(constant_)}};
  nlohmann::json waypoints = nlohmann::json::array();
  for (std::size_t k = 0; k < times_.size(); ++k) {
    waypoints.push_back({{"t", times_[k]}, {"rotation_vector", Vector3Json(points_[k])}});
  }
  return {{"end_condition", SplineEndName(end_)}, {"waypoints", std::move(waypoints)}};
}

}  // namespace detail

Trajectory Trajectory::WithConstantOrientation(const Eigen::Vector3d& rotation_vector,
                                               const std::string& where) const {
  RequireRotationVector(rotation_vector, where + ".orientation.rotation_vector");
  Trajectory copy = *this;
  copy.orientation_ = std::make_shared<detail::OrientationCurve>(rotation_vector);
  return copy;
}

Trajectory Trajectory::WithOrientationWaypoints(std::vector<double> times,
                                                std::vector<Eigen::Vector3d> rotation_vectors,
                                                SplineEnd end, const std::string& where) const {
  const std::string path = where + ".orientation";
  for (std::size_t k = 0; k < rotation_vectors.size(); ++k) {
    RequireRotationVector(rotation_vectors[k], path + ".waypoints[" + std::to_string(k) + "].rotation_vector");
  }
  if (periodic() != (end == SplineEnd::kPeriodic)) {
    throw InputError(path + ".end_condition: " +
                     (periodic() ? std::string("a periodic trajectory needs \"periodic\" orientation "
                                               "waypoints (or a constant orientation), got \"")
                                 : std::string("an open trajectory cannot have a periodic orientation, got \"")) +
                     SplineEndName(end) + "\"");
  }
  if (end == SplineEnd::kPeriodic && rotation_vectors.size() > 1 &&
      rotation_vectors.back() != rotation_vectors.front()) {
    throw InputError(path + ".waypoints[" + std::to_string(rotation_vectors.size() - 1) +
                     "].rotation_vector: a periodic orientation must end at its first waypoint");
  }
  // The spline (and its checks of the times and the count) is the position's.
  Trajectory spline = Waypoints(times, rotation_vectors, end, "orientation", path);
  if (times.back() != duration()) {
    throw InputError(path + ".waypoints[" + std::to_string(times.size() - 1) +
                     "].t: the last orientation waypoint must be at the trajectory's end, t = " +
                     Num(duration()) + " s, got " + Num(times.back()));
  }
  Trajectory copy = *this;
  copy.orientation_ = std::make_shared<detail::OrientationCurve>(std::move(spline), std::move(times),
                                                                 std::move(rotation_vectors), end);
  return copy;
}

OrientationPoint Trajectory::EvaluateOrientation(double t, const Eigen::Vector3d& nominal) const {
  if (orientation_) return orientation_->Evaluate(t);
  return detail::OrientationCurve(nominal).Evaluate(t);
}

}  // namespace cdpm
