// The sensor-set comparison against the LQR bound (sensor_set_comparison.h): the gust's stationary
// RMS against the closed form of an OU-forced oscillator, and on the paper case the properties that
// hold whatever the figures (the LQR bound below no control on every target, the designs of the
// sets as asked). The table is printed: the figures of docs/synthesis.md.
#include "cdpm/design/sensor_set_comparison.h"

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "cdpm/design/fe_model.h"
#include "cdpm/runtime/robot_description.h"

namespace cdpm {
namespace {

// ẍ + 2ζω ẋ + ω² x = f/m per axis, f an OU force of RMS σ and corner a: x is b₀/((s + a)(s² + 2ζω s
// + ω²)) of unit white noise, b₀ = √(2a) σ / m, whose variance is the integral I₃ (Åström 1970,
// ch. 5 §4) of the denominator s³ + a₂ s² + a₁ s + a₀: b₀² a₂ / (2 a₀ (a₁ a₂ − a₀)).
TEST(SensorSetComparison, GustRmsMatchesTheOscillatorsClosedForm) {
  const Eigen::Vector3d omega(3.0, 5.5, 9.0), zeta(0.05, 0.2, 0.7);
  const double m = 20.0, sigma = 5.0, corner = 2.0, a = 2.0 * M_PI * corner;
  LinearModel model;
  model.mass = m * Eigen::Matrix3d::Identity();
  model.ee_dof = 0;
  Eigen::MatrixXd F = Eigen::MatrixXd::Zero(6, 6);
  F.topRightCorner(3, 3).setIdentity();
  for (int i = 0; i < 3; ++i) F(3 + i, i) = -omega[i] * omega[i], F(3 + i, 3 + i) = -2.0 * zeta[i] * omega[i];
  const Eigen::Vector3d rms = GustRms(F, model, sigma, corner, 0.0);
  for (int i = 0; i < 3; ++i) {
    const double a2 = a + 2.0 * zeta[i] * omega[i], a1 = 2.0 * zeta[i] * omega[i] * a + omega[i] * omega[i],
                 a0 = a * omega[i] * omega[i], b0 = std::sqrt(2.0 * a) * sigma / m;
    const double expected = 1e3 * std::sqrt(b0 * b0 * a2 / (2.0 * a0 * (a1 * a2 - a0)));
    EXPECT_NEAR(rms[i], expected, 1e-9 * expected) << "axis " << i;
  }
  // The 60 s window's expectation approaches it from below; a window of 2000 time constants of the
  // slowest axis (ζω = 0.15 1/s) is within 0.1 %.
  SensorSetComparisonOptions o;
  const Eigen::Vector3d finite = GustRms(F, model, sigma, corner, o.gust_duration);
  const Eigen::Vector3d long_window = GustRms(F, model, sigma, corner, 2000.0 / 0.15);
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(finite[i], rms[i]) << i;
    EXPECT_NEAR(long_window[i], rms[i], 1e-3 * rms[i]) << i;
  }
  F(3, 3) = 0.1;  // unstable: no stationary RMS
  EXPECT_TRUE(GustRms(F, model, sigma, corner, 0.0).array().isNaN().all());
}

TEST(SensorSetComparison, PaperCaseAgainstTheLqrBound) {
  RobotDescription robot = PaperRobot();
  robot.elements_per_cable = 5;
  const FeModel model(robot);
  const SensorSetComparison c = ComparePaperSensorSets(model, PaperCircle(), Eigen::Vector3d::Zero(),
                                                       IkMethod::kSag, StructuralDamping{0.0, 1e-5}, ActuatorModel{});
  ASSERT_EQ(c.rows.size(), 6u);
  const SensorSetRow& none = c.rows[0];
  const SensorSetRow& lqr = c.rows[1];
  ASSERT_TRUE(lqr.stable) << lqr.start_status << " / " << lqr.hold_status;
  for (int a = 0; a < 3; ++a) {
    EXPECT_LT(lqr.start_residual_mm[a], none.start_residual_mm[a]) << a;
    EXPECT_LT(lqr.hammer_rms_mm[a], none.hammer_rms_mm[a]) << a;
    EXPECT_LT(lqr.gust_rms_mm[a], none.gust_rms_mm[a]) << a;
  }
  std::printf("%s\n%-44s %-22s %-22s %-22s %-22s %s\n", c.where.c_str(), "row", "start residual x y z",
              "hammer RMS x y z", "hammer settling x y z", "gust RMS x y z", "start / hold: status, zeta");
  for (const SensorSetRow& r : c.rows) {
    std::printf("%-44s %6.3f %6.3f %6.3f  %6.3f %6.3f %6.3f  %6.2f %6.2f %6.2f  %6.3f %6.3f %6.3f  %s %.3f / %s %.3f%s\n",
                r.label.c_str(), r.start_residual_mm[0], r.start_residual_mm[1], r.start_residual_mm[2],
                r.hammer_rms_mm[0], r.hammer_rms_mm[1], r.hammer_rms_mm[2], r.hammer_settling_s[0],
                r.hammer_settling_s[1], r.hammer_settling_s[2], r.gust_rms_mm[0], r.gust_rms_mm[1], r.gust_rms_mm[2],
                r.start_status.c_str(), r.start_min_ee_damping, r.hold_status.c_str(), r.hold_min_ee_damping,
                r.stable ? "" : " (NOT STABLE)");
  }
  // The designs feed back the sets asked for, and the EE-tension one is stable at both points.
  EXPECT_EQ(c.rows[2].key, "ee-tension");
  EXPECT_EQ(c.rows[5].key, "ee-tension,anchor-tension,ee-velocity");
  EXPECT_TRUE(c.rows[2].stable);
}

}  // namespace
}  // namespace cdpm
