#pragma once
// Evaluation of a gain schedule at s (docs/model.md §7): K_T(s), K_L(s), L(s), T_ref(s) and
// the nominal EE position, by linear, PCHIP or spline interpolation between the samples (the gains
// and the nominal configuration each with their own method), with periodic wrap-around or clamping to the range (always reported). The hot path: noexcept, no heap
// allocation, everything preallocated in a workspace and an output sized from the schedule.
#include <Eigen/Core>

#include "cdpm/runtime/gain_schedule.h"

namespace cdpm {

// Scratch space of Evaluate, built from one schedule (usable with any schedule with the same N:
// the search guesses below are only guesses, every interval found is checked against the knots).
struct ScheduleWorkspace {
  explicit ScheduleWorkspace(const GainSchedule& schedule);
  int num_cables = 0;
  int interval_hint = 0;   // last interval used: consecutive calls with nearby s skip the search
  // The interval guess for a random s: floor((s − grid_origin) · grid_scale), exact on a uniform
  // grid of knots and close on a near-uniform one; a miss falls back to bisection.
  double grid_origin = 0.0;
  double grid_scale = 0.0;
  // Periodic schedules: the number of whole periods in s − s_min at the last call beyond the
  // second period, tried first (then the next) before std::fmod; a guess, always checked.
  double wrap_periods = 0.0;
};

// The parts of the schedule Evaluate writes (bit flags; the others keep their previous values).
enum SchedulePart : unsigned {
  kScheduleGains = 1u,        // K_T and K_L (and K_A, K_V of an extended sensor set)
  kScheduleLengths = 2u,      // lengths
  kScheduleTensions = 4u,     // tensions_ref (and anchor_tensions_ref, ee_velocity_ref)
  kScheduleEePosition = 8u,   // ee_position
  kScheduleAll = 15u,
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
  // The sensor set's extra blocks (gain_schedule.h, ScheduleSensors); 0 × 0 / empty when the
  // schedule does not measure them.
  Eigen::MatrixXd K_A;                  // N × N (anchor-tension)
  Eigen::VectorXd anchor_tensions_ref;  // T_a,ref(s): N [N] (anchor-tension)
  Eigen::MatrixXd K_V;                  // N × 3 (ee-velocity)
  Eigen::VectorXd ee_velocity_ref;      // v_ref(s): 3 [m/s] (ee-velocity)
  double s_used = 0.0;           // the s actually evaluated (wrapped or clamped into the range)
  ScheduleRange range = ScheduleRange::kInside;
  bool clamped = false;          // range != kInside: s was outside the range (never silent)
  int interval = 0;              // k such that knots[k] <= s_used <= knots[k + 1]
};

// Writes the schedule at s to *out: the `parts` asked for (a combination of SchedulePart; s_used,
// range, clamped and interval always). noexcept and allocation-free; `workspace` and `out` must
// have been built for a schedule with the same N (CDPM_DEMAND otherwise). Knots are reproduced
// exactly. Periodic schedules wrap s into [s_min, s_max) (period s_max − s_min); others clamp.
// Each value does not depend on which other parts were asked for (bit for bit).
void Evaluate(const GainSchedule& schedule, double s, ScheduleWorkspace* workspace,
              ScheduleEvaluation* out, unsigned parts = kScheduleAll) noexcept;

}  // namespace cdpm
