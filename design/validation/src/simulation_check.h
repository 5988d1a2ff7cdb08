#pragma once
// (d) of the validation (docs/validate-command.md): the nonlinear machine along the trajectory,
// with the schedule and without control.
#include "cdpm/design/schedule_validation.h"

namespace cdpm::detail {

// Runs both simulations (on up to `threads` threads) into report->scheduled / uncontrolled,
// appends the simulation.* checks and, as notes, the max and mean EE errors per axis.
void CheckSimulation(const GainSchedule& schedule, const ValidationOptions& options, int threads,
                     ValidationReport* report);

}  // namespace cdpm::detail
