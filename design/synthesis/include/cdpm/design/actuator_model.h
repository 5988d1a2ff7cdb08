#pragma once
// The actuator model of a design run (docs/model.md §5): what the controller commands
// (winch length or winch rate) and an optional first-order lag between command and winch.
#include <string>

#include "cdpm/runtime/gain_schedule.h"  // ActuatorKind

namespace cdpm {

struct ActuatorModel {
  ActuatorKind kind = ActuatorKind::kRate;  // kRate: u = ΔL̇ (default); kLength: u = ΔL (seed's)
  // τ [s] >= 0, rate only (as in the schedule file). 0: the winch follows the commanded rate
  // exactly; > 0: the winch rate ν follows it through τ ν̇ + ν = u (adds N states).
  double winch_lag = 0.0;

  // Throws InputError naming the field if winch_lag is negative, not finite, or > 0 for length.
  void Validate() const;
};

// Number of closed-loop states for a model with ndof coordinates and N cables:
// 2 ndof (length), 2 ndof + N (rate), 2 ndof + 2N (rate with τ > 0).
int ClosedLoopStateCount(int num_dofs, int num_cables, const ActuatorModel& actuator);

}  // namespace cdpm
