#include "cdpm/runtime/schedule_interpolator.h"

#include <algorithm>
#include <cmath>

#include "cdpm/runtime/demand.h"
#include "row_blend.h"

namespace cdpm {

ScheduleWorkspace::ScheduleWorkspace(const GainSchedule& schedule)
    : num_cables(schedule.num_cables()) {
  const std::vector<double>& knots = schedule.tables().knots;
  const double span = knots.back() - knots.front();
  grid_origin = knots.front();
  grid_scale = span > 0 ? static_cast<double>(knots.size() - 1) / span : 0.0;
}

ScheduleEvaluation::ScheduleEvaluation(const GainSchedule& schedule) {
  const int n = schedule.num_cables();
  K_T.resize(n, n);
  K_L.resize(n);
  lengths.resize(n);
  tensions_ref.resize(n);
  const ScheduleSensors& sensors = schedule.sensors();
  if (sensors.anchor_tension) {
    K_A.resize(n, n);
    anchor_tensions_ref.resize(n);
  }
  if (sensors.ee_velocity) {
    K_V.resize(n, schedule.ee_velocity_size());
    ee_velocity_ref.resize(schedule.ee_velocity_size());
  }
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

// d − q·period for a whole number q when it lies in [0, period): then it is the remainder of
// d / period, which is exactly representable, so the one rounding of std::fma leaves it exact
// (the same bits as std::fmod). NaN when q is not the quotient.
double RemainderWithQuotient(double d, double period, double q) {
  const double r = std::fma(-q, period, d);
  return r >= 0 && r < period ? r : NAN;
}

// d mod period for d >= 2 period, exactly as std::fmod gives it; the quotient of the previous
// call (then its successor: s moving forward) is tried before std::fmod.
double WrapFar(double d, double period, ScheduleWorkspace* workspace) {
  double& q = workspace->wrap_periods;
  double r = RemainderWithQuotient(d, period, q);
  if (r == r) return r;
  r = RemainderWithQuotient(d, period, q + 1);
  if (r == r) {
    q += 1;
    return r;
  }
  r = std::fmod(d, period);
  q = std::nearbyint((d - r) / period);  // a guess for the next call
  return r;
}

// s mapped into [s_min, s_max] and where it fell.
double MapIntoRange(const GainSchedule& schedule, double s, ScheduleWorkspace* workspace,
                    ScheduleRange* range) {
  const double s_min = schedule.s_min(), s_max = schedule.s_max();
  *range = ScheduleRange::kInside;
  if (!std::isfinite(s)) {
    *range = ScheduleRange::kNotFinite;
    return s_min;
  }
  if (schedule.periodic()) {
    if (s >= s_min && s < s_max) return s;
    const double period = s_max - s_min, d = s - s_min;
    // The remainder, exact: within the next period d − period is (Sterbenz), else std::fmod.
    double u = d >= period && d < 2 * period ? d - period
               : d >= 2 * period                 ? WrapFar(d, period, workspace)
                                                 : std::fmod(d, period);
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

// k with knots[k] <= s <= knots[k + 1]: the uniform-grid guess (right for consecutive and random
// s alike on a uniform grid, so the branch stays predictable), the hint and its successor
// (consecutive calls on a non-uniform grid), the guess's neighbours, then bisection.
int FindInterval(const std::vector<double>& knots, double s, const ScheduleWorkspace& workspace) {
  const int last = static_cast<int>(knots.size()) - 2;
  const auto inside = [&](int k) { return k >= 0 && k <= last && knots[k] <= s && (s < knots[k + 1] || k == last); };
  const double u = (s - workspace.grid_origin) * workspace.grid_scale;  // s is finite
  const int guess = u <= 0 ? 0 : u >= last ? last : static_cast<int>(u);
  if (inside(guess)) return guess;
  const int hint = workspace.interval_hint;
  if (inside(hint)) return hint;
  if (inside(hint + 1)) return hint + 1;
  if (inside(guess + 1)) return guess + 1;
  if (inside(guess - 1)) return guess - 1;
  const int k = static_cast<int>(std::upper_bound(knots.begin(), knots.end(), s) - knots.begin()) - 1;
  return std::clamp(k, 0, last);
}

// Rows [first, first + count) of interval k's packed column (ScheduleTables) at t in [0, 1],
// interval width h, into out[0, count): y0 + t (y1 − y0), or the cubic Hermite through y0, y1 with
// slopes m0, m1 (h00 = 1 − h01). Written from y0 with differences: exact at t = 0 and on flat
// stretches, free of cancellation between large values. At the interval's right knot (`at_end`)
// the knot's values exactly.
void BlendRows(Interpolation method, const ScheduleTables& tables, int k, double t, double h,
               bool at_end, Eigen::Index first, Eigen::Index count, double* out) {
  const Eigen::Index rows = tables.values.rows();
  const double* y0 = tables.values.data() + k * rows + first;
  const double* y1 = y0 + rows;
  if (at_end) {
    std::copy(y1, y1 + count, out);
    return;
  }
  if (method == Interpolation::kLinear) {
    detail::LinearRows(y0, y1, t, count, out);
    return;
  }
  const double* m0 = tables.slopes.data() + k * rows + first;
  const double* m1 = m0 + rows;
  const double t2 = t * t, t3 = t2 * t;
  const double h10 = t3 - 2 * t2 + t, h01 = -2 * t3 + 3 * t2, h11 = t3 - t2;
  detail::HermiteRows(y0, y1, m0, m1, h01, h10 * h, h11 * h, count, out);
}

}  // namespace

void Evaluate(const GainSchedule& schedule, double s, ScheduleWorkspace* workspace,
              ScheduleEvaluation* out, unsigned parts) noexcept {
  const int n = schedule.num_cables();
  CDPM_DEMAND(workspace->num_cables == n && out->K_T.rows() == n && out->K_T.cols() == n &&
              out->K_L.size() == n && out->lengths.size() == n && out->tensions_ref.size() == n);
  const ScheduleTables& tables = schedule.tables();
  out->s_used = MapIntoRange(schedule, s, workspace, &out->range);
  out->clamped = out->range != ScheduleRange::kInside;
  const int k = FindInterval(tables.knots, out->s_used, *workspace);
  workspace->interval_hint = k;
  out->interval = k;

  const double h = tables.knots[k + 1] - tables.knots[k];
  const double t = std::clamp((out->s_used - tables.knots[k]) / h, 0.0, 1.0);
  const bool at_end = out->s_used == tables.knots[k + 1];  // the last knot, exactly
  const Interpolation gains = schedule.interpolation(), nominal = schedule.nominal_interpolation();
  // The packed rows (ScheduleTables): K_T (N², column-major), K_L, lengths, tensions_ref (N each),
  // ee_position (3).
  const Eigen::Index nn = Eigen::Index(n) * n;
  if (parts & kScheduleGains) {
    BlendRows(gains, tables, k, t, h, at_end, 0, nn, out->K_T.data());
    BlendRows(gains, tables, k, t, h, at_end, nn, n, out->K_L.data());
  }
  if (parts & kScheduleLengths) BlendRows(nominal, tables, k, t, h, at_end, nn + n, n, out->lengths.data());
  if (parts & kScheduleTensions) {
    BlendRows(nominal, tables, k, t, h, at_end, nn + 2 * n, n, out->tensions_ref.data());
  }
  if (parts & kScheduleEePosition) {
    BlendRows(nominal, tables, k, t, h, at_end, nn + 3 * n, 3, out->ee_position.data());
  }
  const ScheduleSensors& sensors = schedule.sensors();
  if (!sensors.extended()) return;
  // The extended sensor set's rows after PackedSize(N): K_A, K_V, T_a,ref, v_ref.
  const int e = schedule.ee_velocity_size();  // 0, 3 or 6 (a platform's twist)
  CDPM_DEMAND(out->K_A.size() == (sensors.anchor_tension ? nn : 0) && out->K_V.size() == e * n &&
              out->anchor_tensions_ref.size() == (sensors.anchor_tension ? n : 0) &&
              out->ee_velocity_ref.size() == e);
  Eigen::Index at = PackedSize(n);
  const Eigen::Index k_a = sensors.anchor_tension ? nn : 0, k_v = e * n;
  if (parts & kScheduleGains) {
    if (k_a) BlendRows(gains, tables, k, t, h, at_end, at, k_a, out->K_A.data());
    if (k_v) BlendRows(gains, tables, k, t, h, at_end, at + k_a, k_v, out->K_V.data());
  }
  at += k_a + k_v;
  if (parts & kScheduleTensions) {
    if (k_a) BlendRows(nominal, tables, k, t, h, at_end, at, n, out->anchor_tensions_ref.data());
    if (k_v) {
      BlendRows(nominal, tables, k, t, h, at_end, at + (k_a ? n : 0), e, out->ee_velocity_ref.data());
    }
  }
}

}  // namespace cdpm
