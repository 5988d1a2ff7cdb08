#include "cdpm/design/trajectory.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "cdpm/runtime/input_error.h"
#include "support/finite_difference.h"

namespace cdpm {
namespace {

const std::string kExamples = std::string(CDPM_SOURCE_DIR) + "/examples/trajectories/";

// Central differences of p and ṗ against ṗ and p̈ (step cbrt(eps)·max(|t|, 1)); relative norm
// comparison guarded near zero by the size of the quantity's scale.
void ExpectDerivativesMatchFiniteDifferences(const Trajectory& trajectory, double t, double scale) {
  const double h = testing::FdStep(t);
  const TrajectoryPoint at = trajectory.Evaluate(t);
  const TrajectoryPoint plus = trajectory.Evaluate(t + h), minus = trajectory.Evaluate(t - h);
  const Eigen::Vector3d velocity_fd = (plus.position - minus.position) / (2.0 * h);
  const Eigen::Vector3d acceleration_fd = (plus.velocity - minus.velocity) / (2.0 * h);
  EXPECT_LE((velocity_fd - at.velocity).norm(), 1e-8 * std::max(at.velocity.norm(), scale))
      << trajectory.name() << " t = " << t << "\n fd " << velocity_fd.transpose() << "\n an "
      << at.velocity.transpose();
  EXPECT_LE((acceleration_fd - at.acceleration).norm(),
            1e-8 * std::max(at.acceleration.norm(), scale))
      << trajectory.name() << " t = " << t << "\n fd " << acceleration_fd.transpose() << "\n an "
      << at.acceleration.transpose();
}

TEST(Trajectory, PaperCircleIsUniformCircularMotion) {
  const Trajectory circle = PaperCircle();
  EXPECT_TRUE(circle.periodic());
  EXPECT_DOUBLE_EQ(circle.duration(), 10.0);
  const double omega = 2.0 * M_PI / 10.0;
  EXPECT_LT((circle.Evaluate(0.0).position - Eigen::Vector3d(1, 0, 0)).norm(), 1e-15);
  for (double t : {0.0, 1.3, 2.5, 7.77, 9.99}) {
    const TrajectoryPoint p = circle.Evaluate(t);
    // Uniform circular motion: |p| = R, |ṗ| = Rω, p̈ = −ω² p (centripetal), z = 0.
    EXPECT_NEAR(p.position.norm(), 1.0, 1e-15);
    EXPECT_NEAR(p.velocity.norm(), omega, 1e-15);
    EXPECT_LT((p.acceleration + omega * omega * p.position).norm(), 1e-15);
    EXPECT_EQ(p.position.z(), 0.0);
    ExpectDerivativesMatchFiniteDifferences(circle, t, omega);
  }
}

TEST(Trajectory, PeriodicTrajectoryRepeats) {
  const Trajectory circle = Trajectory::Circle(Eigen::Vector3d(0.5, -1, 2), 2.0, 7.0, 0.3);
  for (double t : {0.0, 1.0, 6.5}) {
    for (double shift : {-14.0, 7.0, 70.0}) {
      const TrajectoryPoint a = circle.Evaluate(t), b = circle.Evaluate(t + shift);
      EXPECT_LT((a.position - b.position).norm(), 1e-12);
      EXPECT_LT((a.velocity - b.velocity).norm(), 1e-12);
      EXPECT_LT((a.acceleration - b.acceleration).norm(), 1e-12);
    }
  }
}

TEST(Trajectory, LineFollowsTheQuinticTimeLaw) {
  const Eigen::Vector3d start(1, 2, -1), end(-2, 0, 0.5);
  const double duration = 4.0;
  const Trajectory line = Trajectory::Line(start, end, duration);
  EXPECT_FALSE(line.periodic());
  const TrajectoryPoint first = line.Evaluate(0.0), last = line.Evaluate(duration);
  EXPECT_EQ(first.position, start);
  EXPECT_LT((last.position - end).norm(), 1e-15);
  EXPECT_EQ(first.velocity.norm() + first.acceleration.norm(), 0.0);
  EXPECT_LT(last.velocity.norm() + last.acceleration.norm(), 1e-14);
  // Quintic rest-to-rest law: s(1/2) = 1/2, peak speed ṡ = 15/(8 T) at mid-time, and the peak
  // acceleration 10/(√3 T²) at τ = 1/2 − √3/6 (closed forms of s = 10τ³ − 15τ⁴ + 6τ⁵).
  const TrajectoryPoint mid = line.Evaluate(duration / 2);
  const Eigen::Vector3d delta = end - start;
  EXPECT_LT((mid.position - (start + end) / 2).norm(), 1e-15);
  EXPECT_NEAR(mid.velocity.norm(), 15.0 / 8.0 * delta.norm() / duration, 1e-14);
  const double tau_peak = 0.5 - std::sqrt(3.0) / 6.0;
  EXPECT_NEAR(line.Evaluate(tau_peak * duration).acceleration.norm(),
              10.0 / std::sqrt(3.0) * delta.norm() / (duration * duration), 1e-13);
  for (double t : {0.01, 0.7, 2.0, 3.3, 3.99}) ExpectDerivativesMatchFiniteDifferences(line, t, 1.0);
  // At rest outside [0, T].
  EXPECT_EQ(line.Evaluate(-1.0).position, start);
  EXPECT_EQ(line.Evaluate(9.0).velocity.norm() + line.Evaluate(9.0).acceleration.norm(), 0.0);
}

TEST(Trajectory, ClampedSplineReproducesARestToRestCubic) {
  // p(t) = (3t² − 2t³) d + c on [0, 1] has zero end velocities: the clamped spline through any of
  // its samples is that cubic itself (uniqueness of the interpolating spline).
  const Eigen::Vector3d c(0.1, -0.2, 0.3), d(1.0, 2.0, -0.5);
  auto exact = [&](double t) { return Eigen::Vector3d(c + (3 * t * t - 2 * t * t * t) * d); };
  const std::vector<double> times = {0.0, 0.15, 0.4, 0.45, 0.8, 1.0};
  std::vector<Eigen::Vector3d> points;
  for (double t : times) points.push_back(exact(t));
  const Trajectory spline = Trajectory::Waypoints(times, points);
  for (double t = 0.0; t <= 1.0; t += 0.037) {
    const TrajectoryPoint p = spline.Evaluate(t);
    EXPECT_LT((p.position - exact(t)).norm(), 1e-14) << t;
    EXPECT_LT((p.velocity - (6 * t - 6 * t * t) * d).norm(), 1e-13) << t;
    EXPECT_LT((p.acceleration - (6 - 12 * t) * d).norm(), 1e-12) << t;
  }
}

TEST(Trajectory, NaturalSplineReproducesUniformMotion) {
  const Eigen::Vector3d v(0.3, -0.1, 0.05);
  const std::vector<double> times = {0.0, 1.0, 1.5, 4.0};
  std::vector<Eigen::Vector3d> points;
  for (double t : times) points.push_back(t * v);
  const Trajectory spline = Trajectory::Waypoints(times, points, SplineEnd::kNatural);
  for (double t : {0.2, 1.2, 3.9}) {
    const TrajectoryPoint p = spline.Evaluate(t);
    EXPECT_LT((p.position - t * v).norm(), 1e-14);
    EXPECT_LT((p.velocity - v).norm(), 1e-14);
    EXPECT_LT(p.acceleration.norm(), 1e-14);
  }
}

// The spline is C2: p, ṗ and p̈ agree on both sides of every knot (and across the wrap when
// periodic); it hits every waypoint; its derivatives match finite differences between knots.
void ExpectC2Interpolant(const Trajectory& spline, const std::vector<double>& times,
                         const std::vector<Eigen::Vector3d>& points) {
  const double e = 1e-9;
  for (std::size_t k = 0; k < times.size(); ++k) {
    EXPECT_LT((spline.Evaluate(times[k]).position - points[k]).norm(), 1e-13) << "knot " << k;
    if (k == 0 || k + 1 == times.size()) continue;
    const TrajectoryPoint left = spline.Evaluate(times[k] - e), right = spline.Evaluate(times[k] + e);
    EXPECT_LT((left.position - right.position).norm(), 1e-8) << "knot " << k;
    EXPECT_LT((left.velocity - right.velocity).norm(), 1e-7) << "knot " << k << " " << left.velocity.transpose() << " / " << right.velocity.transpose();
    EXPECT_LT((left.acceleration - right.acceleration).norm(), 1e-6) << "knot " << k;
  }
  for (std::size_t k = 0; k + 1 < times.size(); ++k) {
    ExpectDerivativesMatchFiniteDifferences(spline, 0.5 * (times[k] + times[k + 1]), 1.0);
  }
}

TEST(Trajectory, WaypointSplinesAreC2Interpolants) {
  const std::vector<double> times = {0.0, 1.0, 2.5, 3.0, 5.0};
  const std::vector<Eigen::Vector3d> points = {
      {0, 0, 0}, {0.5, 0.2, -0.1}, {1.0, -0.3, 0.0}, {0.4, -0.6, 0.2}, {-0.5, 0.0, 0.1}};
  const Trajectory clamped = Trajectory::Waypoints(times, points, SplineEnd::kClamped);
  ExpectC2Interpolant(clamped, times, points);
  EXPECT_LT(clamped.Evaluate(0.0).velocity.norm() + clamped.Evaluate(5.0).velocity.norm(), 1e-13);
  const Trajectory natural = Trajectory::Waypoints(times, points, SplineEnd::kNatural);
  ExpectC2Interpolant(natural, times, points);
  EXPECT_LT(natural.Evaluate(0.0).acceleration.norm() + natural.Evaluate(5.0).acceleration.norm(),
            1e-12);

  std::vector<Eigen::Vector3d> loop = points;
  loop.back() = loop.front();
  const Trajectory periodic = Trajectory::Waypoints(times, loop, SplineEnd::kPeriodic);
  EXPECT_TRUE(periodic.periodic());
  ExpectC2Interpolant(periodic, times, loop);
  const TrajectoryPoint before = periodic.Evaluate(5.0 - 1e-9), after = periodic.Evaluate(1e-9);
  EXPECT_LT((before.position - after.position).norm(), 1e-8);
  EXPECT_LT((before.velocity - after.velocity).norm(), 1e-7);
  EXPECT_LT((before.acceleration - after.acceleration).norm(), 1e-6);
  EXPECT_GT(before.velocity.norm(), 0.1);  // a real wrap, not a rest
}

TEST(Trajectory, ThreePointPeriodicSpline) {
  const Trajectory spline = Trajectory::Waypoints({0.0, 1.0, 3.0}, {{0, 0, 0}, {1, 0, 0}, {0, 0, 0}},
                                                  SplineEnd::kPeriodic);
  ExpectC2Interpolant(spline, {0.0, 1.0, 3.0}, {{0, 0, 0}, {1, 0, 0}, {0, 0, 0}});
}

// The spline's moments come from an O(n) banded solve: 50 000 waypoints (a dense system would
// need 20 GB) build, hit their knots and are C2 there, for every end condition.
TEST(Trajectory, LongWaypointListsSolveInLinearMemory) {
  constexpr int kCount = 50000;
  for (const SplineEnd end : {SplineEnd::kClamped, SplineEnd::kNatural, SplineEnd::kPeriodic}) {
    std::vector<double> times(kCount);
    std::vector<Eigen::Vector3d> points(kCount);
    for (int k = 0; k < kCount; ++k) {
      times[k] = 0.05 * k + 0.01 * std::sin(k);  // uneven spacing
      const double phase = 2.0 * M_PI * k / (kCount - 1);  // whole cycles: periodic data
      points[k] = Eigen::Vector3d(std::cos(7 * phase), std::sin(11 * phase), 0.1 * std::sin(300 * phase));
    }
    if (end == SplineEnd::kPeriodic) points.back() = points.front();
    const Trajectory spline = Trajectory::Waypoints(times, points, end);
    for (const int k : {1, 7, kCount / 2, kCount - 2}) {
      EXPECT_LT((spline.Evaluate(times[k]).position - points[k]).norm(), 1e-9) << k;
      const double e = 1e-7;
      const TrajectoryPoint before = spline.Evaluate(times[k] - e), after = spline.Evaluate(times[k] + e);
      EXPECT_LT((before.velocity - after.velocity).norm(), 1e-4) << SplineEndName(end) << " " << k;
      EXPECT_LT((before.acceleration - after.acceleration).norm(), 1e-3) << SplineEndName(end) << " " << k;
    }
  }
}

TEST(Trajectory, JsonRoundTripsExactly) {
  const std::vector<Trajectory> all = {
      PaperCircle(), Trajectory::Circle({0.1, 0.2, -0.3}, 0.7, 3.3, 1.0 / 3.0, "c"),
      Trajectory::Line({0, 0, 0}, {1.0 / 3.0, 0, -2}, 6.0),
      Trajectory::Waypoints({0.0, 0.7, 2.0}, {{0, 0, 0}, {0.1, 0.2, 0.3}, {1, 1, 1}},
                            SplineEnd::kNatural, "w")};
  for (const Trajectory& t : all) {
    const std::string text = t.ToJson();
    const Trajectory back = ParseTrajectoryJson(text);
    EXPECT_EQ(back.ToJson(), text);
    EXPECT_EQ(back.name(), t.name());
    for (double s : {0.0, 0.37, 2.9}) {
      EXPECT_EQ(back.Evaluate(s).position, t.Evaluate(s).position);
      EXPECT_EQ(back.Evaluate(s).acceleration, t.Evaluate(s).acceleration);
    }
  }
}

TEST(Trajectory, ExampleFilesLoad) {
  const Trajectory circle = LoadTrajectoryFile(kExamples + "paper-circle.json");
  EXPECT_EQ(circle.ToJson(), PaperCircle().ToJson());
  const Trajectory line = LoadTrajectoryFile(kExamples + "line.json");
  EXPECT_FALSE(line.periodic());
  const Trajectory waypoints = LoadTrajectoryFile(kExamples + "waypoints.json");
  EXPECT_GT(waypoints.duration(), 0.0);
  const Trajectory loop = LoadTrajectoryFile(kExamples + "waypoints-loop.json");
  EXPECT_TRUE(loop.periodic());
}

struct BadTrajectory {
  const char* what;
  const char* json;
  const char* expected_message;  // a substring of the error
};

void PrintTo(const BadTrajectory& bad, std::ostream* os) { *os << bad.what; }

class TrajectoryRejects : public ::testing::TestWithParam<BadTrajectory> {};

TEST_P(TrajectoryRejects, NamingTheField) {
  const BadTrajectory& bad = GetParam();
  try {
    ParseTrajectoryJson(bad.json, "t.json");
    FAIL() << "accepted: " << bad.json;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(bad.expected_message), std::string::npos)
        << "message: " << e.what();
  }
}

#define HEAD R"("format": "cdpm-trajectory", "version": 1, )"
INSTANTIATE_TEST_SUITE_P(
    Trajectory, TrajectoryRejects,
    ::testing::Values(
        BadTrajectory{"not json", "{", "t.json: invalid JSON"},
        BadTrajectory{"format", R"({"format": "cdpm-robot", "version": 1, "type": "line"})",
                      "t.json.format: expected \"cdpm-trajectory\""},
        BadTrajectory{"type", "{" HEAD R"("type": "spiral"})", "t.json.type: expected one of"},
        BadTrajectory{"radius", "{" HEAD R"("type": "circle", "center": [0,0,0], "radius": -1, "period": 10})",
                      "t.json.radius: expected a number in [1e-06, 10000] m, got -1"},
        BadTrajectory{"missing period", "{" HEAD R"("type": "circle", "center": [0,0,0], "radius": 1})",
                      "t.json: missing field 'period'"},
        BadTrajectory{"typo", "{" HEAD R"("type": "circle", "center": [0,0,0], "radius": 1, "period": 1, "phse": 0})",
                      "t.json: unknown field 'phse'"},
        BadTrajectory{"center size", "{" HEAD R"("type": "circle", "center": [0,0], "radius": 1, "period": 1})",
                      "t.json.center: expected an array of 3 entries"},
        BadTrajectory{"line duration", "{" HEAD R"("type": "line", "start": [0,0,0], "end": [1,0,0], "duration": 0})",
                      "t.json.duration: expected a number in [0.01, 3600] s, got 0"},
        BadTrajectory{"waypoint time", "{" HEAD R"("type": "waypoints", "waypoints": [{"t": 0, "p": [0,0,0]}, {"t": "x", "p": [1,0,0]}]})",
                      "t.json.waypoints[1].t: expected a finite number"},
        BadTrajectory{"decreasing", "{" HEAD R"("type": "waypoints", "waypoints": [{"t": 0, "p": [0,0,0]}, {"t": 2, "p": [1,0,0]}, {"t": 2, "p": [1,1,0]}]})",
                      "t.json.waypoints[2].t: times must increase strictly, got 2 after 2"},
        BadTrajectory{"start time", "{" HEAD R"("type": "waypoints", "waypoints": [{"t": 1, "p": [0,0,0]}, {"t": 2, "p": [1,0,0]}]})",
                      "t.json.waypoints[0].t: the first waypoint must be at t = 0"},
        BadTrajectory{"too few", "{" HEAD R"("type": "waypoints", "waypoints": [{"t": 0, "p": [0,0,0]}]})",
                      "t.json.waypoints: expected at least 2 waypoints"},
        BadTrajectory{"open loop", "{" HEAD R"("type": "waypoints", "end_condition": "periodic", "waypoints": [{"t": 0, "p": [0,0,0]}, {"t": 1, "p": [1,0,0]}, {"t": 2, "p": [1,1,0]}]})",
                      "t.json.waypoints[2].p: a periodic spline must end at its first waypoint"},
        BadTrajectory{"waypoint field", "{" HEAD R"("type": "waypoints", "waypoints": [{"t": 0, "p": [0,0,0], "v": 1}, {"t": 1, "p": [1,0,0]}]})",
                      "t.json.waypoints[0]: unknown field 'v'"},
        BadTrajectory{"huge period", "{" HEAD R"("type": "circle", "center": [0,0,0], "radius": 1, "period": 1e308})",
                      "t.json.period: expected a number in [0.01, 3600] s, got 1e+308"},
        BadTrajectory{"far centre", "{" HEAD R"("type": "circle", "center": [0,0,1e300], "radius": 1, "period": 1})",
                      "t.json.center: expected 3 numbers in [-10000, 10000] m, got (0, 0, 1e+300)"},
        BadTrajectory{"close waypoints", "{" HEAD R"("type": "waypoints", "waypoints": [{"t": 0, "p": [0,0,0]}, {"t": 1e-9, "p": [1,0,0]}]})",
                      "t.json.waypoints[1].t: at least 1e-06 s after the previous waypoint, got 1e-09 after 0"},
        BadTrajectory{"long waypoints", "{" HEAD R"("type": "waypoints", "waypoints": [{"t": 0, "p": [0,0,0]}, {"t": 1e5, "p": [1,0,0]}]})",
                      "t.json.waypoints[1].t: expected a number in [0.01, 3600] s, got 1e+05"}));
#undef HEAD

}  // namespace
}  // namespace cdpm
