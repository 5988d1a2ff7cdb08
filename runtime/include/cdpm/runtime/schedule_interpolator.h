#pragma once
// Evaluation of a gain schedule at s (shared/docs/model.md §7): K_T(s), K_L(s), L(s), T_ref(s) and
// the nominal EE position, by linear, PCHIP or spline interpolation between the samples (the gains
// and the nominal configuration each with their own method), with periodic wrap-around or clamping to the range (always reported). The hot path: noexcept, no heap
// allocation, everything preallocated in a workspace and an output sized from the schedule.
#include <Eigen/Core>

#include "cdpm/runtime/gain_schedule.h"

namespace cdpm {

// Scratch space of Evaluate, sized from one schedule (or any schedule with the same N).
struct ScheduleWorkspace {
  explicit ScheduleWorkspace(const GainSchedule& schedule);
  Eigen::VectorXd packed;  // PackedSize(N): the interpolated column of ScheduleTables
  int interval_hint = 0;   // last interval used: consecutive calls with nearby s skip the search
};

// Where the requested s fell.
enum class ScheduleRange {
  kInside,        // s_min <= s <= s_max, or any finite s of a periodic schedule (wrapped)
  kClampedBelow,  // non-periodic, s < s_min: evaluated at s_min
  kClampedAbove,  // non-periodic, s > s_max: evaluated at s_max
  kNotFinite,     // s is NaN or ±inf: evaluated at s_min
};
const char* ScheduleRangeName(ScheduleRange range);  // "inside", "below", "above", "not-finite"

// The interpolated schedule at one s. Construct once per schedule (allocates), then reuse.
struct ScheduleEvaluation {
  explicit ScheduleEvaluation(const GainSchedule& schedule);
  Eigen::MatrixXd K_T;           // N × N ([m/s]/N for rate, m/N for length)
  Eigen::VectorXd K_L;           // N [1/s] (zeros for length)
  Eigen::VectorXd lengths;       // L(s): N [m]
  Eigen::VectorXd tensions_ref;  // T_ref(s): N [N]
  Eigen::Vector3d ee_position;   // nominal EE position [m]
  double s_used = 0.0;           // the s actually evaluated (wrapped or clamped into the range)
  ScheduleRange range = ScheduleRange::kInside;
  bool clamped = false;          // range != kInside: s was outside the range (never silent)
  int interval = 0;              // k such that knots[k] <= s_used <= knots[k + 1]
};

// Writes the schedule at s to *out. noexcept and allocation-free; `workspace` and `out` must have
// been built for a schedule with the same N (CDPM_DEMAND otherwise). Knots are reproduced exactly.
// Periodic schedules wrap s into [s_min, s_max) (period s_max − s_min); others clamp.
void Evaluate(const GainSchedule& schedule, double s, ScheduleWorkspace* workspace,
              ScheduleEvaluation* out) noexcept;

}  // namespace cdpm
