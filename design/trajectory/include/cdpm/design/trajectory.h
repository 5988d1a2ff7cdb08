#pragma once
// End-effector trajectories p(t) for the schedule synthesis (docs/trajectory-format.md):
// the seed's horizontal circle (the default, periodic), a straight line with a quintic time law,
// and waypoints through a C2 cubic spline. Every trajectory gives p, ṗ, p̈ at any time.
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

namespace cdpm {

// The desired EE motion at one instant, world frame (z up).
struct TrajectoryPoint {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();      // p [m]
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();      // ṗ [m/s]
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();  // p̈ [m/s²]
};

// How a waypoint spline ends.
enum class SplineEnd {
  kClamped,   // zero velocity at the first and last waypoint (the default)
  kNatural,   // zero acceleration at the first and last waypoint
  kPeriodic,  // the last waypoint repeats the first; p, ṗ, p̈ continuous across the wrap
};

// The limits of every trajectory (docs/trajectory-format.md, "Limits"): the factories and the
// file reader refuse values outside them, naming the field and the limit.
struct TrajectoryLimits {
  double max_coordinate = 1e4;    // |x|, |y|, |z| of centre, start, end, waypoints [m]
  double min_radius = 1e-6;       // circle radius R [m], up to max_coordinate
  double min_duration = 1e-2;     // period, duration, last waypoint time [s]
  double max_duration = 3600.0;
  double max_phase = 1e3;         // |phase| [rad]
  double min_time_step = 1e-6;    // between consecutive waypoints [s]
  std::size_t max_waypoints = 100000;  // O(n) spline: 100 000 waypoints take ~10 MB
};
inline constexpr TrajectoryLimits kTrajectoryLimits{};

namespace detail {
class TrajectoryCurve;  // the shape behind a Trajectory (trajectory.cc)
}

// An immutable EE trajectory on t ∈ [0, duration()] [s]. Cheap to copy (shared, const state).
// A periodic trajectory repeats with period duration(); a non-periodic one rests at its first
// point before t = 0 and at its last point after duration() (zero velocity and acceleration).
class Trajectory final {
 public:
  // Horizontal circle p = c + R (cos(ωt + φ), sin(ωt + φ), 0), ω = 2π/period; periodic.
  // Factories validate their arguments and throw InputError naming `where`.<field>.
  static Trajectory Circle(const Eigen::Vector3d& center, double radius, double period,
                           double phase = 0.0, std::string name = "circle",
                           const std::string& where = "trajectory");
  // Straight line from `start` to `end` with the quintic time law
  // s(τ) = 10τ³ − 15τ⁴ + 6τ⁵, τ = t/duration: zero velocity and acceleration at both ends.
  static Trajectory Line(const Eigen::Vector3d& start, const Eigen::Vector3d& end, double duration,
                         std::string name = "line", const std::string& where = "trajectory");
  // A cubic spline (C2) through `points` at strictly increasing `times` starting at 0, per
  // coordinate. kPeriodic needs points.back() == points.front() and at least 3 points.
  static Trajectory Waypoints(std::vector<double> times, std::vector<Eigen::Vector3d> points,
                              SplineEnd end = SplineEnd::kClamped, std::string name = "waypoints",
                              const std::string& where = "trajectory");

  double duration() const;  // [s]
  bool periodic() const;
  const std::string& name() const;
  // p, ṗ, p̈ at time t [s] (any t; see the class comment outside [0, duration()]).
  TrajectoryPoint Evaluate(double t) const;
  // The trajectory file (docs/trajectory-format.md); ParseTrajectoryJson reads it back exactly.
  std::string ToJson() const;

 private:
  explicit Trajectory(std::shared_ptr<const detail::TrajectoryCurve> curve);
  std::shared_ptr<const detail::TrajectoryCurve> curve_;
};

// The seed's circle (docs/model.md §1): centre (0, 0, 0), R = 1 m, period 10 s.
Trajectory PaperCircle();

// Parses and validates a trajectory file; InputError names the JSON path ("trajectory.radius:
// expected a positive number, got -1"). `where` prefixes every path.
Trajectory ParseTrajectoryJson(const std::string& json_text,
                               const std::string& where = "trajectory");
Trajectory LoadTrajectoryFile(const std::string& path);

const char* SplineEndName(SplineEnd end);

}  // namespace cdpm
