// The "rest" end condition of the waypoint spline (docs/trajectory-format.md, "waypoints"): zero
// velocity and acceleration at the first and last waypoint, so the curve is C² across the rest
// before and after (a clamped spline's acceleration jumps there); against closed forms (two
// waypoints: the line's quintic; three: the quartics), finite differences, and the file.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "cdpm/design/trajectory.h"
#include "cdpm/runtime/input_error.h"
#include "support/finite_difference.h"

namespace cdpm {
namespace {

// max over p, ṗ, p̈ of |X(t + ε) − X(t − ε)|.
double Jump(const Trajectory& trajectory, double t, double eps) {
  const TrajectoryPoint a = trajectory.Evaluate(t - eps), b = trajectory.Evaluate(t + eps);
  return std::max({(b.position - a.position).norm(), (b.velocity - a.velocity).norm(),
                   (b.acceleration - a.acceleration).norm()});
}

// An irregular path: uneven times, a sharp turn (the cogiro tour's shape, scaled).
Trajectory Tour(int waypoints) {
  const std::vector<double> all_times = {0.0, 6.0, 12.0, 20.0, 23.5};
  const std::vector<Eigen::Vector3d> all_points = {{-5.0, -3.0, 1.5}, {0.0, 0.0, 3.0}, {5.0, 3.0, 2.0},
                                                   {4.0, -3.0, 1.5}, {4.2, -2.0, 1.0}};
  return Trajectory::Waypoints({all_times.begin(), all_times.begin() + waypoints},
                               {all_points.begin(), all_points.begin() + waypoints}, SplineEnd::kRest, "tour");
}

TEST(RestSpline, TwoWaypointsAreTheLinesQuinticLaw) {
  const Eigen::Vector3d a(1.0, -2.0, 0.5), b(-3.0, 1.0, 2.5);
  const Trajectory rest = Trajectory::Waypoints({0.0, 4.0}, {a, b}, SplineEnd::kRest);
  const Trajectory line = Trajectory::Line(a, b, 4.0);
  for (double t : {0.0, 0.3, 1.0, 2.0, 2.7, 3.9, 4.0}) {
    const TrajectoryPoint p = rest.Evaluate(t), q = line.Evaluate(t);
    EXPECT_LT((p.position - q.position).norm(), 1e-14) << t;
    EXPECT_LT((p.velocity - q.velocity).norm(), 1e-14) << t;
    EXPECT_LT((p.acceleration - q.acceleration).norm(), 1e-14) << t;
  }
}

TEST(RestSpline, ThreeWaypointsAreTwoQuartics) {
  // 0 → 1 → 0 at t = 0, 1, 2 (per coordinate, scaled): M_1 = 12 (δ_1 − δ_0)/(h_0 + h_1) = −12, so
  // p = 4t³ − 3t⁴ on [0, 1] (p(1) = 1, ṗ(1) = 0, p̈(1) = −12) and its mirror image on [1, 2].
  const Eigen::Vector3d scale(1.0, -2.0, 0.5);
  const Trajectory rest =
      Trajectory::Waypoints({0.0, 1.0, 2.0}, {Eigen::Vector3d::Zero(), scale, Eigen::Vector3d::Zero()}, SplineEnd::kRest);
  for (double t : {0.0, 0.25, 0.5, 0.8, 1.0, 1.3, 1.75, 2.0}) {
    const double u = t <= 1.0 ? t : 2.0 - t, sign = t <= 1.0 ? 1.0 : -1.0;
    const TrajectoryPoint p = rest.Evaluate(t);
    EXPECT_LT((p.position - (4 * u * u * u - 3 * u * u * u * u) * scale).norm(), 1e-14) << t;
    EXPECT_LT((p.velocity - sign * (12 * u * u - 12 * u * u * u) * scale).norm(), 1e-13) << t;
    EXPECT_LT((p.acceleration - (24 * u - 36 * u * u) * scale).norm(), 1e-13) << t;
  }
}

TEST(RestSpline, IsC2AtEveryWaypointAndAcrossTheRest) {
  for (int waypoints : {2, 3, 4, 5}) {
    const Trajectory tour = Tour(waypoints);
    const double end = tour.duration();
    for (double t : {0.0, end}) {
      const TrajectoryPoint p = tour.Evaluate(t);
      EXPECT_LT(p.velocity.norm(), 1e-14) << waypoints << " t = " << t;
      EXPECT_LT(p.acceleration.norm(), 1e-14) << waypoints << " t = " << t;
    }
    // Every knot, the two ends included: the jumps of p, ṗ, p̈ shrink with ε like 2ε × (|ṗ|, |p̈|,
    // |p⃛| <= 2 here); a step in p̈ (the clamped spline's 0.4 m/s² at t = 0) would stay.
    std::vector<double> knots = {0.0, 6.0, 12.0, 20.0, 23.5};
    knots.resize(static_cast<std::size_t>(waypoints));
    for (double t : knots) {
      const double coarse = Jump(tour, t, 1e-4), fine = Jump(tour, t, 1e-6);
      EXPECT_LT(coarse, 4e-4) << waypoints << " t = " << t;
      EXPECT_LT(fine, 4e-6) << waypoints << " t = " << t;
      EXPECT_GT(coarse / std::max(fine, 1e-300), 50.0) << waypoints << " t = " << t;
    }
    // The analytic ṗ and p̈ are the derivatives of p and ṗ inside every segment.
    for (double t : {0.4, 3.0, 5.9, 6.1, 9.0, 13.0, 19.7, 21.0, 23.2}) {
      if (t >= end) continue;
      const double h = testing::FdStep(t);
      const TrajectoryPoint at = tour.Evaluate(t), plus = tour.Evaluate(t + h), minus = tour.Evaluate(t - h);
      EXPECT_LE(((plus.position - minus.position) / (2 * h) - at.velocity).norm(), 1e-8 * std::max(at.velocity.norm(), 1.0))
          << waypoints << " t = " << t;
      EXPECT_LE(((plus.velocity - minus.velocity) / (2 * h) - at.acceleration).norm(),
                1e-8 * std::max(at.acceleration.norm(), 1.0))
          << waypoints << " t = " << t;
    }
  }
  // The clamped spline through the same points does jump in p̈ at t = 0 (what "rest" removes).
  const Trajectory clamped = Trajectory::Waypoints({0.0, 6.0, 12.0, 20.0},
                                                   {{-5.0, -3.0, 1.5}, {0.0, 0.0, 3.0}, {5.0, 3.0, 2.0}, {4.0, -3.0, 1.5}});
  EXPECT_GT(Jump(clamped, 0.0, 1e-6), 0.1);
}

TEST(RestSpline, ReadsAndWritesTheEndConditionAndOrientation) {
  const std::string text = R"({"format": "cdpm-trajectory", "version": 1, "type": "waypoints", "end_condition": "rest",
    "waypoints": [{"t": 0, "p": [0, 0, 0]}, {"t": 2, "p": [1, 0, 0]}, {"t": 5, "p": [1, 1, 0]}],
    "orientation": {"end_condition": "rest", "waypoints": [{"t": 0, "rotation_vector": [0, 0, 0]},
                                                           {"t": 5, "rotation_vector": [0, 0, 0.3]}]}})";
  const Trajectory read = ParseTrajectoryJson(text, "t.json");
  const Trajectory again = ParseTrajectoryJson(read.ToJson(), "again");
  EXPECT_EQ(again.ToJson(), read.ToJson());
  EXPECT_NE(read.ToJson().find("\"rest\""), std::string::npos);
  // The orientation: ω and α vanish at both ends, and about a fixed axis θ(t) is the quintic law.
  for (double t : {0.0, 5.0}) {
    EXPECT_LT(read.EvaluateOrientation(t).angular_velocity.norm(), 1e-15) << t;
    EXPECT_LT(read.EvaluateOrientation(t).angular_acceleration.norm(), 1e-15) << t;
  }
  const double tau = 0.3, theta = 0.3 * tau * tau * tau * (10 - 15 * tau + 6 * tau * tau);
  EXPECT_NEAR(read.EvaluateOrientation(5 * tau).rotation_vector.z(), theta, 1e-15);
  try {
    ParseTrajectoryJson(R"({"format": "cdpm-trajectory", "version": 1, "type": "waypoints", "end_condition": "still",
      "waypoints": [{"t": 0, "p": [0, 0, 0]}, {"t": 2, "p": [1, 0, 0]}]})",
                        "t.json");
    FAIL() << "accepted end_condition \"still\"";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("t.json.end_condition"), std::string::npos) << message;
    EXPECT_NE(message.find("rest"), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
  EXPECT_THROW(Trajectory::Waypoints({0.0}, {Eigen::Vector3d::Zero()}, SplineEnd::kRest), InputError);
}

}  // namespace
}  // namespace cdpm
