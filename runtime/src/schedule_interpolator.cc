#include "cdpm/runtime/schedule_interpolator.h"

#include <algorithm>
#include <cmath>

#include "cdpm/runtime/demand.h"

namespace cdpm {

ScheduleWorkspace::ScheduleWorkspace(const GainSchedule& schedule)
    : packed(PackedSize(schedule.num_cables())) {}

ScheduleEvaluation::ScheduleEvaluation(const GainSchedule& schedule) {
  const int n = schedule.num_cables();
  K_T.resize(n, n);
  K_L.resize(n);
  lengths.resize(n);
  tensions_ref.resize(n);
}

const char* ScheduleRangeName(ScheduleRange range) {
  switch (range) {
    case ScheduleRange::kInside: return "inside";
    case ScheduleRange::kClampedBelow: return "below";
    case ScheduleRange::kClampedAbove: return "above";
    case ScheduleRange::kNotFinite: return "not-finite";
  }
  return "unknown";
}

namespace {

// s mapped into [s_min, s_max] and where it fell.
double MapIntoRange(const GainSchedule& schedule, double s, ScheduleRange* range) {
  const double s_min = schedule.s_min(), s_max = schedule.s_max();
  *range = ScheduleRange::kInside;
  if (!std::isfinite(s)) {
    *range = ScheduleRange::kNotFinite;
    return s_min;
  }
  if (schedule.periodic()) {
    if (s >= s_min && s < s_max) return s;
    double u = std::fmod(s - s_min, s_max - s_min);  // exact
    if (u < 0) u += s_max - s_min;
    // Rounding of s_min + u may step past s_max by an ulp; the seam value is the same there.
    return std::min(s_min + u, s_max);
  }
  if (s < s_min) {
    *range = ScheduleRange::kClampedBelow;
    return s_min;
  }
  if (s > s_max) {
    *range = ScheduleRange::kClampedAbove;
    return s_max;
  }
  return s;
}

// k with knots[k] <= s <= knots[k + 1]; tries the hint and its successor before bisecting.
int FindInterval(const std::vector<double>& knots, double s, int hint) {
  const int last = static_cast<int>(knots.size()) - 2;
  const auto inside = [&](int k) { return k >= 0 && k <= last && knots[k] <= s && (s < knots[k + 1] || k == last); };
  if (inside(hint)) return hint;
  if (inside(hint + 1)) return hint + 1;
  const int k = static_cast<int>(std::upper_bound(knots.begin(), knots.end(), s) - knots.begin()) - 1;
  return std::clamp(k, 0, last);
}

// y0 + t (y1 − y0), or the cubic Hermite through y0, y1 with slopes m0, m1 (h00 = 1 − h01), on
// whole columns or on row blocks of them. Written from y0 with differences: exact at t = 0 and on
// flat stretches, free of cancellation between large values. (A template: on whole columns the
// compiler keeps the fixed alignment, ~25 ns per step faster than row blocks.)
template <typename Y, typename M, typename V>
void Blend(bool cubic, const Y& y0, const Y& y1, const M& m0, const M& m1, double t, double h, V&& v) {
  if (!cubic) {
    v.noalias() = y0 + t * (y1 - y0);
    return;
  }
  const double t2 = t * t, t3 = t2 * t;
  const double h10 = t3 - 2 * t2 + t, h01 = -2 * t3 + 3 * t2, h11 = t3 - t2;
  v.noalias() = y0 + h01 * (y1 - y0) + (h10 * h) * m0 + (h11 * h) * m1;
}

// Rows [first, first + count) of interval k's packed column at t in [0, 1], interval width h.
void InterpolateRows(Interpolation method, const ScheduleTables& tables, int k, double t, double h,
                     Eigen::Index first, Eigen::Index count, Eigen::VectorXd* packed) {
  const bool cubic = method != Interpolation::kLinear;
  const auto y0 = tables.values.col(k).segment(first, count);
  const auto y1 = tables.values.col(k + 1).segment(first, count);
  // Linear rows never read slopes (the table may be empty): y0, y1 stand in for them.
  Blend(cubic, y0, y1, cubic ? tables.slopes.col(k).segment(first, count) : y0,
        cubic ? tables.slopes.col(k + 1).segment(first, count) : y1, t, h, packed->segment(first, count));
}

}  // namespace

void Evaluate(const GainSchedule& schedule, double s, ScheduleWorkspace* workspace,
              ScheduleEvaluation* out) noexcept {
  const int n = schedule.num_cables();
  CDPM_DEMAND(workspace->packed.size() == PackedSize(n) && out->K_T.rows() == n &&
              out->K_T.cols() == n && out->K_L.size() == n && out->lengths.size() == n &&
              out->tensions_ref.size() == n);
  const ScheduleTables& tables = schedule.tables();
  out->s_used = MapIntoRange(schedule, s, &out->range);
  out->clamped = out->range != ScheduleRange::kInside;
  const int k = FindInterval(tables.knots, out->s_used, workspace->interval_hint);
  workspace->interval_hint = k;
  out->interval = k;

  const double h = tables.knots[k + 1] - tables.knots[k];
  const double t = std::clamp((out->s_used - tables.knots[k]) / h, 0.0, 1.0);
  Eigen::VectorXd& v = workspace->packed;
  if (out->s_used == tables.knots[k + 1]) {
    v = tables.values.col(k + 1);  // the last knot, exactly
  } else if (schedule.interpolation() == schedule.nominal_interpolation()) {
    const bool cubic = schedule.interpolation() != Interpolation::kLinear;
    const auto y0 = tables.values.col(k), y1 = tables.values.col(k + 1);
    Blend(cubic, y0, y1, cubic ? tables.slopes.col(k) : y0, cubic ? tables.slopes.col(k + 1) : y1, t, h, v);
  } else {
    const Eigen::Index gains = GainRows(n);
    InterpolateRows(schedule.interpolation(), tables, k, t, h, 0, gains, &v);
    InterpolateRows(schedule.nominal_interpolation(), tables, k, t, h, gains, v.size() - gains, &v);
  }
  int at = 0;
  Eigen::Map<Eigen::VectorXd>(out->K_T.data(), n * n) = v.segment(at, n * n);
  at += n * n;
  out->K_L = v.segment(at, n);
  at += n;
  out->lengths = v.segment(at, n);
  at += n;
  out->tensions_ref = v.segment(at, n);
  at += n;
  out->ee_position = v.segment<3>(at);
}

}  // namespace cdpm
