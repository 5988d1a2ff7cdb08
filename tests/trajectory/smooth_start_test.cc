// The circle with a smooth start (Trajectory::RampedCircle) and the stationary hold
// (docs/trajectory-format.md): the time law is C² (θ, θ̇, θ̈ continuous, so p, ṗ, p̈ are), its
// analytic derivatives match finite differences, and both round-trip through the file.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "cdpm/design/trajectory.h"
#include "cdpm/runtime/input_error.h"
#include "support/finite_difference.h"

namespace cdpm {
namespace {

const Eigen::Vector3d kCenter(0.2, -0.1, 0.3);
constexpr double kRadius = 1.0, kPeriod = 10.0, kPhase = 0.4, kRamp = 3.0;

Trajectory Ramped() { return Trajectory::RampedCircle(kCenter, kRadius, kPeriod, kPhase, kRamp, "smooth"); }

// max over p, ṗ, p̈ of |X(t + ε) − X(t − ε)|.
double Jump(const Trajectory& trajectory, double t, double eps) {
  const TrajectoryPoint a = trajectory.Evaluate(t - eps), b = trajectory.Evaluate(t + eps);
  return std::max({(b.position - a.position).norm(), (b.velocity - a.velocity).norm(),
                   (b.acceleration - a.acceleration).norm()});
}

TEST(SmoothStart, TimeLawIsC2AtBothEndsOfTheRamp) {
  const Trajectory smooth = Ramped();
  EXPECT_FALSE(smooth.periodic());
  EXPECT_DOUBLE_EQ(smooth.duration(), kRamp + kPeriod);
  // At the ends (t = 0 joins the rest before the start, t = T_r the uniform circle) the jumps of
  // p, ṗ, p̈ over [t − ε, t + ε] vanish with ε (a discontinuity would not shrink): linearly, as
  // 2ε × (|ṗ|, |p̈|, |p⃛| <= 1 here); a step in p̈ of the size ω²R = 0.39 m/s² would stay.
  for (double t : {0.0, kRamp}) {
    const double coarse = Jump(smooth, t, 1e-4), fine = Jump(smooth, t, 1e-6);
    EXPECT_LT(coarse, 2e-4) << "t = " << t;
    EXPECT_LT(fine, 2e-6) << "t = " << t;
    EXPECT_GT(coarse / std::max(fine, 1e-300), 50.0) << "t = " << t;  // shrinks ~ ε
  }
  // The one-sided finite differences of p̈ on both sides of T_r agree with the analytic jerk
  // bound: p''' is bounded, so the left and right differences of p̈ stay finite and close to
  // those of ṗ's derivative.
  const double omega = 2.0 * M_PI / kPeriod, h = 1e-5;
  const TrajectoryPoint at = smooth.Evaluate(kRamp);
  const Eigen::Vector3d left = (at.velocity - smooth.Evaluate(kRamp - h).velocity) / h;
  const Eigen::Vector3d right = (smooth.Evaluate(kRamp + h).velocity - at.velocity) / h;
  EXPECT_LT((left - at.acceleration).norm(), 1e-4);
  EXPECT_LT((right - at.acceleration).norm(), 1e-4);
  // Rest at t = 0, the full rate at T_r, and the uniform circle after it with phase φ + ω(t − T_r/2).
  EXPECT_EQ(smooth.Evaluate(0.0).velocity.norm(), 0.0);
  EXPECT_EQ(smooth.Evaluate(0.0).acceleration.norm(), 0.0);
  EXPECT_LT((smooth.Evaluate(0.0).position - (kCenter + Eigen::Vector3d(std::cos(kPhase), std::sin(kPhase), 0))).norm(),
            1e-15);
  EXPECT_NEAR(smooth.Evaluate(kRamp).velocity.norm(), omega * kRadius, 1e-14);
  const Trajectory uniform = Trajectory::Circle(kCenter, kRadius, kPeriod, kPhase - 0.5 * omega * kRamp);
  for (double t : {kRamp, 4.0, 8.5, kRamp + kPeriod, 20.0}) {
    const TrajectoryPoint a = smooth.Evaluate(t), b = uniform.Evaluate(t);
    EXPECT_LT((a.position - b.position).norm(), 1e-12) << t;
    EXPECT_LT((a.velocity - b.velocity).norm(), 1e-12) << t;
    EXPECT_LT((a.acceleration - b.acceleration).norm(), 1e-12) << t;
  }
}

TEST(SmoothStart, AnalyticDerivativesMatchFiniteDifferences) {
  const Trajectory smooth = Ramped();
  for (double t : {0.3, 1.0, 1.5, 2.2, 2.9, 3.5, 7.0}) {
    const double h = testing::FdStep(t);
    const TrajectoryPoint at = smooth.Evaluate(t), plus = smooth.Evaluate(t + h), minus = smooth.Evaluate(t - h);
    const Eigen::Vector3d v_fd = (plus.position - minus.position) / (2 * h);
    const Eigen::Vector3d a_fd = (plus.velocity - minus.velocity) / (2 * h);
    EXPECT_LE((v_fd - at.velocity).norm(), 1e-8 * std::max(at.velocity.norm(), 1.0)) << t;
    EXPECT_LE((a_fd - at.acceleration).norm(), 1e-8 * std::max(at.acceleration.norm(), 1.0)) << t;
  }
  // The rate rises monotonically from 0 to ω over the ramp (smoothstep).
  double previous = -1.0;
  for (int k = 0; k <= 30; ++k) {
    const double speed = smooth.Evaluate(kRamp * k / 30.0).velocity.norm();
    EXPECT_GT(speed, previous);
    previous = speed;
  }
}

TEST(SmoothStart, HoldIsStationary) {
  const Trajectory hold = Trajectory::Hold({0.0, 0.5, -1.0}, 12.0);
  EXPECT_FALSE(hold.periodic());
  EXPECT_EQ(hold.duration(), 12.0);
  for (double t : {-1.0, 0.0, 6.0, 12.0, 30.0}) {
    const TrajectoryPoint p = hold.Evaluate(t);
    EXPECT_EQ(p.position, Eigen::Vector3d(0.0, 0.5, -1.0));
    EXPECT_EQ(p.velocity.norm(), 0.0);
    EXPECT_EQ(p.acceleration.norm(), 0.0);
  }
}

TEST(SmoothStart, FilesRoundTrip) {
  for (const Trajectory& t : {Ramped(), Trajectory::Hold({0, 0, 0}, 10.0, "held")}) {
    const std::string text = t.ToJson();
    const Trajectory back = ParseTrajectoryJson(text);
    EXPECT_EQ(back.ToJson(), text);
    EXPECT_EQ(back.duration(), t.duration());
    for (double s : {0.0, 1.7, 5.0, 14.0}) {
      EXPECT_EQ(back.Evaluate(s).position, t.Evaluate(s).position);
      EXPECT_EQ(back.Evaluate(s).acceleration, t.Evaluate(s).acceleration);
    }
  }
  // Without the field the circle's file is today's, byte for byte.
  EXPECT_EQ(PaperCircle().ToJson().find("ramp_time"), std::string::npos);
  EXPECT_EQ(PaperCircle().ToJson(),
            "{\n  \"center\": [\n    0.0,\n    0.0,\n    0.0\n  ],\n  \"format\": \"cdpm-trajectory\",\n"
            "  \"name\": \"paper-circle\",\n  \"period\": 10.0,\n  \"phase\": 0.0,\n  \"radius\": 1.0,\n"
            "  \"type\": \"circle\",\n  \"version\": 1\n}\n");
  const Trajectory parsed = ParseTrajectoryJson(
      R"({"format": "cdpm-trajectory", "version": 1, "type": "hold", "position": [1, 2, 3], "duration": 5})");
  EXPECT_EQ(parsed.Evaluate(2.0).position, Eigen::Vector3d(1, 2, 3));
}

TEST(SmoothStart, RejectsBadFields) {
  const std::string head = R"({"format": "cdpm-trajectory", "version": 1, )";
  auto message = [&](const std::string& body) {
    try {
      ParseTrajectoryJson(head + body, "t.json");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(message(R"("type": "circle", "center": [0,0,0], "radius": 1, "period": 10, "ramp_time": 0})"),
            "t.json.ramp_time: expected a number in [0.01, 3600] s, got 0");
  EXPECT_EQ(message(R"("type": "hold", "position": [0,0], "duration": 1})"),
            "t.json.position: expected an array of 3 entries, got an array [0,0]");
  EXPECT_EQ(message(R"("type": "hold", "position": [0,0,0], "duration": -1})"),
            "t.json.duration: expected a number in [0.01, 3600] s, got -1");
  EXPECT_EQ(message(R"("type": "hold", "position": [0,0,0], "duration": 1, "radius": 1})"),
            "t.json: unknown field 'radius'");
}

}  // namespace
}  // namespace cdpm
