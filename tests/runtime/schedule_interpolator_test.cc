#include "cdpm/runtime/schedule_interpolator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "runtime/schedule_fixtures.h"

namespace cdpm {
namespace {

using testing::MakeSchedule;

const Interpolation kMethods[] = {Interpolation::kLinear, Interpolation::kPchip, Interpolation::kSpline};

// The packed column of an evaluation (ScheduleTables order).
Eigen::VectorXd Packed(const ScheduleEvaluation& e) {
  const int n = static_cast<int>(e.K_L.size());
  Eigen::VectorXd v(PackedSize(n));
  v << Eigen::Map<const Eigen::VectorXd>(e.K_T.data(), n * n), e.K_L, e.lengths, e.tensions_ref,
      e.ee_position;
  return v;
}

Eigen::VectorXd At(const GainSchedule& schedule, double s, ScheduleRange* range = nullptr) {
  ScheduleWorkspace workspace(schedule);
  ScheduleEvaluation out(schedule);
  Evaluate(schedule, s, &workspace, &out);
  if (range != nullptr) *range = out.range;
  return Packed(out);
}

// Non-uniform knots; smooth positive data with distinct values per entry.
std::vector<double> Knots() { return {0.0, 0.4, 1.0, 1.3, 2.5, 3.0, 4.2, 5.0}; }
double Smooth(int r, double s) { return 10.0 + r + std::sin(1.3 * s + 0.7 * r) * (1 + 0.1 * r); }

TEST(ScheduleInterpolator, ReproducesTheKnotsExactly) {
  for (const Interpolation method : kMethods) {
    for (const bool periodic : {false, true}) {
      const double s_max = periodic ? 5.6 : 5.0;
      const GainSchedule schedule = GainSchedule::FromData(MakeSchedule(Knots(), Smooth, method, periodic, s_max));
      ScheduleWorkspace workspace(schedule);
      ScheduleEvaluation out(schedule);
      // Backwards, so the interval hint is always wrong on the first try.
      for (int k = schedule.num_samples() - 1; k >= 0; --k) {
        const ScheduleSample& x = schedule.data().samples[k];
        Evaluate(schedule, x.s, &workspace, &out);
        EXPECT_EQ(out.K_T, x.K_T) << k;
        EXPECT_EQ(out.K_L, x.K_L) << k;
        EXPECT_EQ(out.lengths, x.lengths) << k;
        EXPECT_EQ(out.tensions_ref, x.tensions_ref) << k;
        EXPECT_EQ(out.ee_position, x.ee_position) << k;
        EXPECT_FALSE(out.clamped);
      }
      // Periodic: s_max is the seam, where the first sample's values hold exactly.
      if (periodic) {
        EXPECT_EQ(At(schedule, s_max), schedule.tables().values.col(0));
      }
    }
  }
}

TEST(ScheduleInterpolator, ReproducesLinearDataWithBothMethods) {
  const auto linear = [](int r, double s) { return 3.0 + 0.5 * r + (0.25 - 0.1 * r) * s + 20.0; };
  std::mt19937 random(3);
  std::uniform_real_distribution<double> in_range(0.0, 5.0);
  for (const Interpolation method : kMethods) {
    const GainSchedule schedule = GainSchedule::FromData(MakeSchedule(Knots(), linear, method, false, 5.0));
    ScheduleWorkspace workspace(schedule);
    ScheduleEvaluation out(schedule);
    for (int trial = 0; trial < 200; ++trial) {
      const double s = in_range(random);
      Evaluate(schedule, s, &workspace, &out);
      const Eigen::VectorXd v = Packed(out);
      for (int r = 0; r < v.size(); ++r) {
        // Rounding only: a few ulps of values of magnitude ~ 25.
        ASSERT_NEAR(v[r], linear(r, s), 1e-13) << InterpolationName(method) << " s = " << s << " r = " << r;
      }
    }
  }
}

// Moler, Numerical Computing with MATLAB (2004), §3.4 (pchiptx): on x = 0, 1, 2, y = 0, 1, 4 the
// slopes are d = (0, 3/2, 4): d_1 is the harmonic mean 2/(1/1 + 1/3), the one-sided end slope
// ((2h+h)δ_0 − hδ_1)/(2h) = 0 at x = 0 and (3·3 − 1)/2 = 4 at x = 2. The Hermite cubic then gives
// p(0.5) = 1/2 − 3/16 = 0.3125 and p(1.5) = 1/2 + 3/16 + 2 − 1/2 = 2.1875.
TEST(ScheduleInterpolator, PchipMatchesTheClosedFormOfMolersExample) {
  const double y[] = {0.0, 1.0, 4.0};
  const auto data = [&](int r, double s) { return 1.0 + y[static_cast<int>(s)] * (r == 0 ? 1.0 : 0.0); };
  const GainSchedule schedule =
      GainSchedule::FromData(MakeSchedule({0.0, 1.0, 2.0}, data, Interpolation::kPchip, false, 2.0));
  EXPECT_DOUBLE_EQ(schedule.tables().slopes(0, 0), 0.0);
  EXPECT_DOUBLE_EQ(schedule.tables().slopes(0, 1), 1.5);
  EXPECT_DOUBLE_EQ(schedule.tables().slopes(0, 2), 4.0);
  EXPECT_DOUBLE_EQ(At(schedule, 0.5)[0], 1.0 + 0.3125);
  EXPECT_DOUBLE_EQ(At(schedule, 1.5)[0], 1.0 + 2.1875);
}

TEST(ScheduleInterpolator, PchipNeverOvershootsMonotoneData) {
  // Steps of very different sizes, flat stretches and a descending entry: a cubic spline would
  // overshoot here.
  const std::vector<double> knots = {0.0, 1.0, 1.1, 2.0, 4.0, 4.2, 6.0, 7.0};
  const double rising[] = {0.0, 0.0, 5.0, 5.1, 5.2, 30.0, 30.0, 31.0};
  const auto data = [&](int r, double s) {
    const int k = static_cast<int>(std::find(knots.begin(), knots.end(), s) - knots.begin());
    return 1000.0 + (r % 2 == 0 ? rising[k] : -rising[k] * (1 + r));
  };
  const GainSchedule schedule = GainSchedule::FromData(MakeSchedule(knots, data, Interpolation::kPchip, false, 7.0));
  const GainSchedule linear = GainSchedule::FromData(MakeSchedule(knots, data, Interpolation::kLinear, false, 7.0));
  ScheduleWorkspace workspace(schedule);
  ScheduleEvaluation out(schedule);
  Eigen::VectorXd previous = At(schedule, 0.0);
  double max_difference_from_linear = 0.0;
  for (int i = 1; i <= 7000; ++i) {
    const double s = 7.0 * i / 7000;
    Evaluate(schedule, s, &workspace, &out);
    const Eigen::VectorXd v = Packed(out);
    const int k = out.interval;
    const Eigen::VectorXd lo = schedule.tables().values.col(k).cwiseMin(schedule.tables().values.col(k + 1));
    const Eigen::VectorXd hi = schedule.tables().values.col(k).cwiseMax(schedule.tables().values.col(k + 1));
    for (int r = 0; r < v.size(); ++r) {
      // Rounding only: a few ulps of values of magnitude <= 2000. An overshoot would be O(1).
      const double ulps = 8 * std::numeric_limits<double>::epsilon() * 2000;
      ASSERT_GE(v[r], lo[r] - ulps) << "s = " << s << " r = " << r;
      ASSERT_LE(v[r], hi[r] + ulps) << "s = " << s << " r = " << r;
      // Each entry keeps the direction of its data (rising for even r, falling for odd r).
      if (r % 2 == 0) {
        ASSERT_GE(v[r], previous[r] - ulps) << "s = " << s << " r = " << r;
      } else {
        ASSERT_LE(v[r], previous[r] + ulps) << "s = " << s << " r = " << r;
      }
    }
    max_difference_from_linear = std::max(max_difference_from_linear, (v - At(linear, s)).cwiseAbs().maxCoeff());
    previous = v;
  }
  EXPECT_GT(max_difference_from_linear, 0.1) << "the test must exercise a cubic, not a line";
}

TEST(ScheduleInterpolator, PeriodicScheduleIsContinuousAcrossTheSeam) {
  for (const Interpolation method : kMethods) {
    // The last sample 0.6 before s_max: the seam interval wraps to samples[0].
    const GainSchedule schedule = GainSchedule::FromData(MakeSchedule(Knots(), Smooth, method, true, 5.6));
    const Eigen::VectorXd seam = At(schedule, 0.0);
    for (const double eps : {1e-3, 1e-6, 1e-9}) {
      const double jump_left = (At(schedule, 5.6 - eps) - seam).cwiseAbs().maxCoeff();
      const double jump_right = (At(schedule, eps) - seam).cwiseAbs().maxCoeff();
      // Lipschitz: the data's slopes are O(10), so a jump must shrink like eps.
      EXPECT_LT(jump_left, 50 * eps) << InterpolationName(method);
      EXPECT_LT(jump_right, 50 * eps) << InterpolationName(method);
    }
    if (method != Interpolation::kLinear) {
      // C1 at the seam: one-sided difference quotients agree.
      const double h = 1e-6;
      const Eigen::VectorXd left = (seam - At(schedule, 5.6 - h)) / h;
      const Eigen::VectorXd right = (At(schedule, h) - seam) / h;
      EXPECT_LT((left - right).cwiseAbs().maxCoeff(), 1e-4);
    }
    // Wrap-around: s and s + k·P are the same point, never clamped.
    ScheduleRange range;
    for (const double s : {0.3, 2.7, 5.5}) {
      for (const double shift : {5.6, 3 * 5.6, -5.6, -11 * 5.6}) {
        EXPECT_LT((At(schedule, s + shift, &range) - At(schedule, s)).cwiseAbs().maxCoeff(), 1e-10);
        EXPECT_EQ(range, ScheduleRange::kInside);
      }
    }
  }
}

TEST(ScheduleInterpolator, ReportsClampingAndNeverHidesIt) {
  for (const Interpolation method : kMethods) {
    const GainSchedule schedule = GainSchedule::FromData(MakeSchedule(Knots(), Smooth, method, false, 5.0));
    ScheduleWorkspace workspace(schedule);
    ScheduleEvaluation out(schedule);
    Evaluate(schedule, -0.5, &workspace, &out);
    EXPECT_TRUE(out.clamped);
    EXPECT_EQ(out.range, ScheduleRange::kClampedBelow);
    EXPECT_EQ(out.s_used, 0.0);
    EXPECT_EQ(Packed(out), schedule.tables().values.col(0));
    Evaluate(schedule, 7.0, &workspace, &out);
    EXPECT_TRUE(out.clamped);
    EXPECT_EQ(out.range, ScheduleRange::kClampedAbove);
    EXPECT_EQ(out.s_used, 5.0);
    EXPECT_EQ(Packed(out), schedule.tables().values.col(7));
    Evaluate(schedule, 5.0, &workspace, &out);
    EXPECT_FALSE(out.clamped);
    for (const double bad : {std::nan(""), std::numeric_limits<double>::infinity()}) {
      Evaluate(schedule, bad, &workspace, &out);
      EXPECT_TRUE(out.clamped);
      EXPECT_EQ(out.range, ScheduleRange::kNotFinite);
      EXPECT_TRUE(Packed(out).allFinite());
    }
    const GainSchedule periodic = GainSchedule::FromData(MakeSchedule(Knots(), Smooth, method, true, 5.6));
    ScheduleRange range;
    At(periodic, 1e6, &range);
    EXPECT_EQ(range, ScheduleRange::kInside);
    At(periodic, -std::numeric_limits<double>::infinity(), &range);
    EXPECT_EQ(range, ScheduleRange::kNotFinite);
  }
}

TEST(ScheduleInterpolator, IntervalHintNeverChangesTheResult) {
  const GainSchedule schedule =
      GainSchedule::FromData(MakeSchedule(Knots(), Smooth, Interpolation::kPchip, true, 5.6));
  ScheduleWorkspace warm(schedule);
  ScheduleEvaluation out(schedule);
  std::mt19937 random(11);
  std::uniform_real_distribution<double> any(-20.0, 20.0);
  for (int trial = 0; trial < 500; ++trial) {
    const double s = trial % 3 == 0 ? any(random) : 0.01 * trial;
    Evaluate(schedule, s, &warm, &out);
    ASSERT_EQ(Packed(out), At(schedule, s)) << s;  // At() starts from a cold workspace
  }
}

// The nominal lengths along the circle are sinusoids; the periodic C2 spline interpolates them to
// O(h^4): |error| <= (5/384) h^4 max|f^(4)| (Hall and Meyer, J. Approx. Theory 16, 1976; de Boor,
// A Practical Guide to Splines, ch. IV), while PCHIP, which flattens every extremum, errs by O(h^2).
// Far beyond the first periods the wrap reuses the previous call's period count (std::fma);
// it must give std::fmod's remainder bit for bit, forwards, backwards and after jumps.
TEST(ScheduleInterpolator, WrapFarFromTheFirstPeriodIsExactlyTheRemainder) {
  const double s_min = 0.0, s_max = 5.6, period = s_max - s_min;
  const GainSchedule schedule =
      GainSchedule::FromData(MakeSchedule(Knots(), Smooth, Interpolation::kPchip, true, s_max));
  ScheduleWorkspace workspace(schedule);
  ScheduleEvaluation out(schedule);
  std::mt19937 random(7);
  std::uniform_real_distribution<double> jump(-1e6, 1e6);
  std::vector<double> s_values;
  for (int k = 0; k < 20000; ++k) s_values.push_back(3 * period + 1e-3 * k);  // crosses 3 seams
  for (int k = 0; k < 2000; ++k) s_values.push_back(1e4 - 1e-3 * k);         // backwards
  for (int k = 0; k < 2000; ++k) s_values.push_back(jump(random));
  s_values.push_back(100 * period);  // an exact multiple: the seam
  for (const double s : s_values) {
    Evaluate(schedule, s, &workspace, &out);
    double u = std::fmod(s - s_min, period);
    if (u < 0) u += period;
    const double expected = std::min(s_min + u, s_max);
    ASSERT_EQ(out.s_used, expected) << "s = " << s;
    ASSERT_EQ(out.range, ScheduleRange::kInside);
  }
}

TEST(ScheduleInterpolator, PeriodicSplineMeetsItsErrorBoundOnASinusoid) {
  constexpr double kPeriod = 10.0, kAmplitude = 0.75;
  constexpr int kSamples = 40;
  const double omega = 2 * M_PI / kPeriod, h = kPeriod / kSamples;
  const auto sinusoid = [&](int r, double s) { return 27.0 + kAmplitude * std::sin(omega * s + 0.4 * r); };
  std::vector<double> knots;
  for (int k = 0; k < kSamples; ++k) knots.push_back(k * h);
  const double bound = 5.0 / 384.0 * std::pow(h, 4) * kAmplitude * std::pow(omega, 4);
  double spline_error = 0, pchip_error = 0;
  for (const Interpolation method : {Interpolation::kSpline, Interpolation::kPchip}) {
    const GainSchedule schedule = GainSchedule::FromData(MakeSchedule(knots, sinusoid, method, true, kPeriod));
    double& error = method == Interpolation::kSpline ? spline_error : pchip_error;
    for (double s = 0; s < kPeriod; s += h / 17) {
      const Eigen::VectorXd v = At(schedule, s);
      for (int r = 0; r < v.size(); ++r) error = std::max(error, std::abs(v[r] - sinusoid(r, s)));
    }
  }
  EXPECT_LE(spline_error, bound);
  EXPECT_GT(pchip_error, 20 * bound) << "PCHIP's extremum error, the reason for the spline";
}

// C2 at interior knots: one-sided second differences agree (for PCHIP they differ by O(1)).
TEST(ScheduleInterpolator, SplineIsTwiceContinuouslyDifferentiableAtTheKnots) {
  for (const bool periodic : {false, true}) {
    const double s_max = periodic ? 5.6 : 5.0;
    const GainSchedule schedule =
        GainSchedule::FromData(MakeSchedule(Knots(), Smooth, Interpolation::kSpline, periodic, s_max));
    const double d = 1e-4;
    for (const double knot : {0.4, 1.3, 3.0, 4.2}) {
      const Eigen::VectorXd left =
          (At(schedule, knot) - 2 * At(schedule, knot - d) + At(schedule, knot - 2 * d)) / (d * d);
      const Eigen::VectorXd right =
          (At(schedule, knot + 2 * d) - 2 * At(schedule, knot + d) + At(schedule, knot)) / (d * d);
      // Each one-sided difference is off by ~ d·|f'''| from f''(knot), plus rounding ~ eps·10/d².
      EXPECT_LT((left - right).cwiseAbs().maxCoeff(), 1e-2) << "knot " << knot;
    }
  }
}

// Gains and nominal configuration each follow their own method, row block by row block.
TEST(ScheduleInterpolator, GainsAndNominalConfigurationUseTheirOwnMethods) {
  ScheduleData mixed = MakeSchedule(Knots(), Smooth, Interpolation::kPchip, true, 5.6);
  mixed.nominal_interpolation = Interpolation::kSpline;
  const GainSchedule both = GainSchedule::FromData(mixed);
  const GainSchedule pchip = GainSchedule::FromData(MakeSchedule(Knots(), Smooth, Interpolation::kPchip, true, 5.6));
  const GainSchedule spline = GainSchedule::FromData(MakeSchedule(Knots(), Smooth, Interpolation::kSpline, true, 5.6));
  const int gains = GainRows(both.num_cables());
  for (const double s : {0.2, 1.1, 2.9, 5.3}) {
    const Eigen::VectorXd v = At(both, s);
    EXPECT_EQ(v.head(gains), At(pchip, s).head(gains));
    EXPECT_EQ(v.tail(v.size() - gains), At(spline, s).tail(v.size() - gains));
  }
}

// Each part alone is the full evaluation's, bit for bit, with fresh or warm workspaces, across
// methods (gains and nominal configuration each their own), wraps and a non-uniform grid.
TEST(ScheduleInterpolator, PartsAloneEqualTheFullEvaluation) {
  for (const Interpolation gains : kMethods) {
    for (const Interpolation nominal : kMethods) {
      ScheduleData data = MakeSchedule(Knots(), Smooth, gains, /*periodic=*/true, 5.6);
      data.nominal_interpolation = nominal;
      const GainSchedule schedule = GainSchedule::FromData(data);
      ScheduleWorkspace warm(schedule);
      std::mt19937 random(7);
      std::uniform_real_distribution<double> uniform(-3.0, 15.0);
      for (int trial = 0; trial < 200; ++trial) {
        const double s = trial % 3 == 0 ? Knots()[trial % Knots().size()] : uniform(random);
        const Eigen::VectorXd full = At(schedule, s);
        ScheduleEvaluation out(schedule);
        out.K_T.setConstant(-1.0);
        out.K_L.setConstant(-1.0);
        out.lengths.setConstant(-1.0);
        out.tensions_ref.setConstant(-1.0);
        out.ee_position.setConstant(-1.0);
        for (const unsigned part : {kScheduleGains, kScheduleLengths, kScheduleTensions, kScheduleEePosition}) {
          Evaluate(schedule, s, &warm, &out, part);
        }
        EXPECT_EQ(Packed(out), full) << "s = " << s;
      }
    }
  }
}

// Only the asked-for parts are written.
TEST(ScheduleInterpolator, PartsLeaveTheOthersAlone) {
  const GainSchedule schedule = GainSchedule::FromData(MakeSchedule(Knots(), Smooth, Interpolation::kPchip, false, 5.0));
  ScheduleWorkspace workspace(schedule);
  ScheduleEvaluation out(schedule);
  out.lengths.setConstant(-7.0);
  out.ee_position.setConstant(-7.0);
  Evaluate(schedule, 1.1, &workspace, &out, kScheduleGains | kScheduleTensions);
  EXPECT_EQ(out.lengths, Eigen::VectorXd::Constant(out.lengths.size(), -7.0));
  EXPECT_EQ(out.ee_position, Eigen::Vector3d::Constant(-7.0));
  EXPECT_NE(out.tensions_ref[0], 0.0);
}

}  // namespace
}  // namespace cdpm
