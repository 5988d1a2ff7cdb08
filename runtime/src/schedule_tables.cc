#include "schedule_tables.h"

#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <vector>

#include "cdpm/runtime/demand.h"
#include "schedule_format.h"

namespace cdpm::detail {
namespace {

void Pack(const ScheduleSample& x, int n, const ScheduleSensors& sensors, int velocity_size,
          Eigen::Ref<Eigen::VectorXd> column) {
  int at = 0;
  column.segment(at, n * n) = Eigen::Map<const Eigen::VectorXd>(x.K_T.data(), n * n);
  at += n * n;
  column.segment(at, n) = x.K_L;
  at += n;
  column.segment(at, n) = x.lengths;
  at += n;
  column.segment(at, n) = x.tensions_ref;
  at += n;
  column.segment(at, 3) = x.ee_position;
  at += 3;
  if (!sensors.extended()) return;
  if (sensors.anchor_tension) {
    column.segment(at, n * n) = Eigen::Map<const Eigen::VectorXd>(x.K_A.data(), n * n);
    at += n * n;
  }
  if (sensors.ee_velocity) {
    const int e = velocity_size;
    column.segment(at, e * n) = Eigen::Map<const Eigen::VectorXd>(x.K_V.data(), e * n);
    at += e * n;
  }
  if (sensors.anchor_tension) {
    column.segment(at, n) = x.anchor_tensions_ref;
    at += n;
  }
  if (sensors.ee_velocity) column.segment(at, velocity_size) = x.ee_velocity_ref;
}

bool SameSign(double a, double b) { return (a > 0 && b > 0) || (a < 0 && b < 0); }

// Fritsch–Carlson slopes as in Moler's pchip (Numerical Computing with MATLAB, §3.4):
// the weighted harmonic mean of the neighbouring secants, zero at a local extremum.
double InteriorSlope(double h0, double delta0, double h1, double delta1) {
  if (!SameSign(delta0, delta1)) return 0.0;
  const double w1 = 2 * h1 + h0, w2 = h1 + 2 * h0;
  return (w1 + w2) / (w1 / delta0 + w2 / delta1);
}

// Moler's one-sided three-point end slope, kept shape preserving.
double EndSlope(double h0, double delta0, double h1, double delta1) {
  double d = ((2 * h0 + h1) * delta0 - h0 * delta1) / (h0 + h1);
  if (!SameSign(d, delta0)) {
    d = 0.0;
  } else if (!SameSign(delta0, delta1) && std::fabs(d) > std::fabs(3 * delta0)) {
    d = 3 * delta0;
  }
  return d;
}

Eigen::MatrixXd PchipSlopes(const std::vector<double>& knots, const Eigen::MatrixXd& values,
                            bool periodic) {
  const Eigen::Index m = static_cast<Eigen::Index>(knots.size());
  const Eigen::Index intervals = m - 1;
  Eigen::VectorXd h(intervals);
  for (Eigen::Index k = 0; k < intervals; ++k) h[k] = knots[k + 1] - knots[k];
  Eigen::MatrixXd delta(values.rows(), intervals);
  for (Eigen::Index k = 0; k < intervals; ++k) {
    delta.col(k) = (values.col(k + 1) - values.col(k)) / h[k];
  }
  Eigen::MatrixXd slopes(values.rows(), m);
  for (Eigen::Index r = 0; r < values.rows(); ++r) {
    for (Eigen::Index k = 1; k < intervals; ++k) {
      slopes(r, k) = InteriorSlope(h[k - 1], delta(r, k - 1), h[k], delta(r, k));
    }
    if (periodic) {
      // The seam is an interior knot: its left neighbour is the last interval.
      slopes(r, 0) = InteriorSlope(h[intervals - 1], delta(r, intervals - 1), h[0], delta(r, 0));
      slopes(r, m - 1) = slopes(r, 0);
    } else if (intervals == 1) {
      slopes(r, 0) = slopes(r, 1) = delta(r, 0);
    } else {
      slopes(r, 0) = EndSlope(h[0], delta(r, 0), h[1], delta(r, 1));
      slopes(r, m - 1) = EndSlope(h[intervals - 1], delta(r, intervals - 1), h[intervals - 2],
                                  delta(r, intervals - 2));
    }
  }
  return slopes;
}

// Slopes of the C2 cubic spline (de Boor, A Practical Guide to Splines, ch. IV): at every knot k,
//   h_k m_{k−1} + 2 (h_{k−1} + h_k) m_k + h_{k−1} m_{k+1} = 3 (h_k δ_{k−1} + h_{k−1} δ_k),
// cyclic for a periodic table (its last knot repeats the first), natural ends (f'' = 0) otherwise.
// One sparse LU for all rows: load time stays linear in the number of samples.
Eigen::MatrixXd SplineSlopes(const std::vector<double>& knots, const Eigen::MatrixXd& values,
                             bool periodic) {
  const Eigen::Index m = static_cast<Eigen::Index>(knots.size());
  const Eigen::Index unknowns = periodic ? m - 1 : m;
  std::vector<Eigen::Triplet<double>> entries;
  Eigen::MatrixXd rhs(unknowns, values.rows());
  const auto h = [&](Eigen::Index k) { return knots[k + 1] - knots[k]; };
  const auto delta = [&](Eigen::Index k) -> Eigen::VectorXd {
    return (values.col(k + 1) - values.col(k)) / h(k);
  };
  for (Eigen::Index k = 0; k < unknowns; ++k) {
    if (!periodic && (k == 0 || k == m - 1)) {
      const Eigen::Index interval = k == 0 ? 0 : m - 2, other = k == 0 ? 1 : m - 2;
      entries.emplace_back(k, k, 2.0);
      entries.emplace_back(k, other, 1.0);
      rhs.row(k) = 3.0 * delta(interval).transpose();
      continue;
    }
    // The interval ending at knot k starts at the previous knot (cyclically for a periodic table).
    const Eigen::Index before = k == 0 ? unknowns - 1 : k - 1, next = (k + 1) % unknowns;
    const double h0 = h(before), h1 = h(k);
    entries.emplace_back(k, before, h1);
    entries.emplace_back(k, k, 2.0 * (h0 + h1));
    entries.emplace_back(k, next, h0);  // duplicates (two distinct knots) add up, as they should
    rhs.row(k) = 3.0 * (h1 * delta(before) + h0 * delta(k)).transpose();
  }
  Eigen::SparseMatrix<double> system(unknowns, unknowns);
  system.setFromTriplets(entries.begin(), entries.end());
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu(system);
  CDPM_DEMAND(lu.info() == Eigen::Success);  // strictly diagonally dominant for h > 0
  const Eigen::MatrixXd solution = lu.solve(rhs);
  Eigen::MatrixXd slopes(values.rows(), m);
  slopes.leftCols(unknowns) = solution.transpose();
  if (periodic) slopes.col(m - 1) = slopes.col(0);
  return slopes;
}

// The slopes of the rows [first, first + count) for a cubic method; linear rows keep zeros.
void FillSlopes(Interpolation method, const ScheduleTables& tables, bool periodic, Eigen::Index first,
                Eigen::Index count, Eigen::MatrixXd* slopes) {
  if (method == Interpolation::kLinear || count == 0) return;
  const Eigen::MatrixXd rows = tables.values.middleRows(first, count);
  slopes->middleRows(first, count) = method == Interpolation::kPchip
                                         ? PchipSlopes(tables.knots, rows, periodic)
                                         : SplineSlopes(tables.knots, rows, periodic);
}

}  // namespace

ScheduleTables BuildScheduleTables(const ScheduleData& data) {
  const int n = data.robot.num_cables();
  const std::size_t count = data.samples.size();
  const bool extra_knot = data.periodic && data.samples.back().s < data.s_max;
  ScheduleTables tables;
  tables.knots.reserve(count + 1);
  for (const auto& x : data.samples) tables.knots.push_back(x.s);
  if (extra_knot) tables.knots.push_back(data.s_max);
  const int velocity_size = EeVelocitySize(data.robot.platform.has_value());
  const int extra_gains = ExtraGainRows(n, data.sensors, velocity_size);
  const int extra_nominal = ExtraNominalRows(n, data.sensors, velocity_size);
  tables.values.resize(PackedSize(n) + extra_gains + extra_nominal,
                       static_cast<Eigen::Index>(tables.knots.size()));
  for (std::size_t k = 0; k < count; ++k) {
    Pack(data.samples[k], n, data.sensors, velocity_size,
         tables.values.col(static_cast<Eigen::Index>(k)));
  }
  if (extra_knot) tables.values.col(static_cast<Eigen::Index>(count)) = tables.values.col(0);
  if (data.interpolation != Interpolation::kLinear ||
      data.nominal_interpolation != Interpolation::kLinear) {
    const Eigen::Index gains = GainRows(n);
    tables.slopes.setZero(tables.values.rows(), tables.values.cols());
    FillSlopes(data.interpolation, tables, data.periodic, 0, gains, &tables.slopes);
    FillSlopes(data.nominal_interpolation, tables, data.periodic, gains, PackedSize(n) - gains,
               &tables.slopes);
    FillSlopes(data.interpolation, tables, data.periodic, PackedSize(n), extra_gains, &tables.slopes);
    FillSlopes(data.nominal_interpolation, tables, data.periodic, PackedSize(n) + extra_gains,
               extra_nominal, &tables.slopes);
  }
  return tables;
}

// Finite inputs can still overflow in differences (s from −1e308 to 1e308, gains of ±1e308);
// the evaluation must stay finite, so the tables are checked term by term.
// A spline's slopes couple every sample, so one huge value makes every interval overflow: the
// first interval would name a sample far from it. Values are checked over every interval first;
// slopes non-finite at every knot then name the sample of the largest magnitude.
void RequireFiniteInterpolation(const ScheduleTables& t, const ScheduleData& data) {
  const Eigen::Index intervals = static_cast<Eigen::Index>(t.knots.size()) - 1;
  for (Eigen::Index k = 0; k < intervals; ++k) {
    const double h = t.knots[k + 1] - t.knots[k];
    const bool finite = std::isfinite(h) && h > 0 &&
                        ((t.values.col(k).cwiseAbs() + t.values.col(k + 1).cwiseAbs()).allFinite());
    if (!finite) {
      Fail(SamplePath(std::min<std::size_t>(k + 1, data.samples.size() - 1)),
           "values too large to interpolate from s = " + Num(t.knots[k]) + " to s = " + Num(t.knots[k + 1]) +
               " (overflow)");
    }
  }
  bool every_slope_overflows = t.slopes.size() != 0;
  for (Eigen::Index k = 0; k < t.slopes.cols() && every_slope_overflows; ++k) {
    every_slope_overflows = !t.slopes.col(k).allFinite();
  }
  if (every_slope_overflows) {
    Eigen::Index largest = 0;
    t.values.leftCols(static_cast<Eigen::Index>(data.samples.size())).cwiseAbs().colwise().maxCoeff().maxCoeff(&largest);
    Fail(SamplePath(static_cast<std::size_t>(largest)),
         "values too large to interpolate (their slopes overflow; this sample has the largest magnitude)");
  }
  for (Eigen::Index k = 0; k < intervals; ++k) {
    const double h = t.knots[k + 1] - t.knots[k];
    const std::size_t sample = std::min<std::size_t>(k + 1, data.samples.size() - 1);
    bool finite = std::isfinite(h) && h > 0 &&
                  ((t.values.col(k).cwiseAbs() + t.values.col(k + 1).cwiseAbs()).allFinite());
    if (finite && t.slopes.size() != 0) {
      finite = (h * (t.slopes.col(k).cwiseAbs() + t.slopes.col(k + 1).cwiseAbs())).allFinite();
    }
    if (!finite) {
      Fail(SamplePath(sample), "values too large to interpolate from s = " + Num(t.knots[k]) +
                                   " to s = " + Num(t.knots[k + 1]) + " (overflow)");
    }
  }
}

}  // namespace cdpm::detail
