#pragma once
// End-effector trajectories p(t) for the schedule synthesis (docs/trajectory-format.md):
// the seed's horizontal circle (the default, periodic; optionally with a smooth C² start), a
// straight line with a quintic time law, waypoints through a C2 cubic spline, and a stationary
// hold. Every trajectory gives p, ṗ, p̈ at any time, and, for a rigid platform, optionally its
// orientation R with ω and α (constant, or waypoints interpolated C²).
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

// The desired orientation of a rigid platform at one instant, world frame (docs/model.md §9).
struct OrientationPoint {
  Eigen::Vector3d rotation_vector = Eigen::Vector3d::Zero();       // φ, R = exp([φ]×) [rad]
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();          // R: body frame → world frame
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();      // ω, Ṙ Rᵀ = [ω]× [rad/s]
  Eigen::Vector3d angular_acceleration = Eigen::Vector3d::Zero();  // α = ω̇ [rad/s²]
};

// How a waypoint spline ends.
enum class SplineEnd {
  kClamped,   // zero velocity at the first and last waypoint (the default)
  kNatural,   // zero acceleration at the first and last waypoint
  kPeriodic,  // the last waypoint repeats the first; p, ṗ, p̈ continuous across the wrap
  // Zero velocity and zero acceleration at the first and last waypoint: the first and last
  // segments are quartics (one quintic, 10τ³ − 15τ⁴ + 6τ⁵, for two waypoints), so the curve is C²
  // across the rest before and after, where a clamped spline's acceleration jumps.
  kRest,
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
class TrajectoryCurve;    // the shape behind a Trajectory (trajectory.cc)
class OrientationCurve;   // its optional orientation (trajectory_orientation.cc)
}

// An immutable EE trajectory on t ∈ [0, duration()] [s]. Cheap to copy (shared, const state).
// A periodic trajectory repeats with period duration(); a non-periodic one rests at its first
// point before t = 0 and at its last point after duration() (zero velocity and acceleration),
// except the ramped circle, which keeps turning after duration().
class Trajectory final {
 public:
  // Horizontal circle p = c + R (cos(ωt + φ), sin(ωt + φ), 0), ω = 2π/period; periodic.
  // Factories validate their arguments and throw InputError naming `where`.<field>.
  static Trajectory Circle(const Eigen::Vector3d& center, double radius, double period,
                           double phase = 0.0, std::string name = "circle",
                           const std::string& where = "trajectory");
  // The same circle with a smooth start: p = c + R (cos θ(t), sin θ(t), 0) whose angular rate
  // ramps from 0 to ω over ramp_time T_r > 0 with the C¹ smoothstep θ̇ = ω (3τ² − 2τ³),
  // τ = t/T_r, so θ, θ̇ and θ̈ (hence p, ṗ, p̈) are continuous:
  //   θ(t) = φ + ω T_r (τ³ − τ⁴/2) for t < T_r,   θ(t) = φ + ω (t − T_r/2) after.
  // Not periodic: duration = T_r + period; it keeps turning at rate ω after the duration and
  // rests at its start point before t = 0.
  static Trajectory RampedCircle(const Eigen::Vector3d& center, double radius, double period,
                                 double phase, double ramp_time, std::string name = "circle",
                                 const std::string& where = "trajectory");
  // The EE held at `position` for `duration` [s] (ṗ = p̈ = 0); not periodic.
  static Trajectory Hold(const Eigen::Vector3d& position, double duration, std::string name = "hold",
                         const std::string& where = "trajectory");
  // Straight line from `start` to `end` with the quintic time law
  // s(τ) = 10τ³ − 15τ⁴ + 6τ⁵, τ = t/duration: zero velocity and acceleration at both ends.
  static Trajectory Line(const Eigen::Vector3d& start, const Eigen::Vector3d& end, double duration,
                         std::string name = "line", const std::string& where = "trajectory");
  // A cubic spline (C2) through `points` at strictly increasing `times` starting at 0, per
  // coordinate (kRest: quartic end segments). kPeriodic needs points.back() == points.front() and
  // at least 3 points.
  static Trajectory Waypoints(std::vector<double> times, std::vector<Eigen::Vector3d> points,
                              SplineEnd end = SplineEnd::kClamped, std::string name = "waypoints",
                              const std::string& where = "trajectory");

  double duration() const;  // [s]
  bool periodic() const;
  const std::string& name() const;
  // The file's "type": "circle", "line", "waypoints" or "hold".
  std::string type() const;
  // p, ṗ, p̈ at time t [s] (any t; see the class comment outside [0, duration()]).
  TrajectoryPoint Evaluate(double t) const;
  // The trajectory file (docs/trajectory-format.md); ParseTrajectoryJson reads it back exactly.
  std::string ToJson() const;

  // Orientation of a rigid platform (docs/trajectory-format.md, "orientation"). Without one the
  // platform holds the robot's nominal orientation. Both return a copy with the orientation set
  // and throw InputError naming `where`.orientation...:
  // - constant: R = exp([φ]×), |φ| <= π [rad];
  Trajectory WithConstantOrientation(const Eigen::Vector3d& rotation_vector,
                                     const std::string& where = "trajectory") const;
  // - waypoints: the rotation vector φ(t) through (times, rotation_vectors) by the C² cubic spline
  //   of Waypoints (same end conditions; clamped: ω = 0 at both ends), |φ_k| <= π, the first at
  //   t = 0, the last at duration(); a periodic trajectory needs the periodic end condition, an
  //   open one one of the others. R(t) = exp([φ(t)]×), ω = J_l(φ) φ̇, α = J_l(φ) φ̈ + J̇_l(φ) φ̇
  //   (J_l the left Jacobian of SO(3)), so R, ω and α are continuous wherever φ, φ̇, φ̈ are.
  Trajectory WithOrientationWaypoints(std::vector<double> times,
                                      std::vector<Eigen::Vector3d> rotation_vectors,
                                      SplineEnd end = SplineEnd::kClamped,
                                      const std::string& where = "trajectory") const;
  bool has_orientation() const { return orientation_ != nullptr; }
  // R, ω, α at time t [s]; outside [0, duration()] as the position (a periodic orientation repeats,
  // an open one rests at its first or last value, also after a ramped circle's end). Without an
  // orientation: exp([nominal]×) at rest.
  OrientationPoint EvaluateOrientation(double t, const Eigen::Vector3d& nominal = Eigen::Vector3d::Zero()) const;

 private:
  explicit Trajectory(std::shared_ptr<const detail::TrajectoryCurve> curve);
  std::shared_ptr<const detail::TrajectoryCurve> curve_;
  std::shared_ptr<const detail::OrientationCurve> orientation_;  // null: the robot's nominal
};

// The left Jacobian of SO(3) at the rotation vector φ: ω = J_l(φ) φ̇ for R = exp([φ]×) [-];
// *derivative (optional): J̇_l(φ) φ̇ for the rate φ̇ [rad/s²], so that α = J_l φ̈ + J̇_l φ̇.
Eigen::Matrix3d LeftJacobianSo3(const Eigen::Vector3d& phi, const Eigen::Vector3d& phi_dot = Eigen::Vector3d::Zero(),
                                Eigen::Vector3d* derivative = nullptr);

// The seed's circle (docs/model.md §1): centre (0, 0, 0), R = 1 m, period 10 s.
Trajectory PaperCircle();

// Parses and validates a trajectory file; InputError names the JSON path ("trajectory.radius:
// expected a positive number, got -1"). `where` prefixes every path.
Trajectory ParseTrajectoryJson(const std::string& json_text,
                               const std::string& where = "trajectory");
Trajectory LoadTrajectoryFile(const std::string& path);

const char* SplineEndName(SplineEnd end);

}  // namespace cdpm
