#pragma once
// (d) of the validation (docs/validate-command.md): the nonlinear machine along the trajectory,
// with the schedule and without control.
#include "cdpm/design/schedule_validation.h"

namespace cdpm::detail {

// The simulated time when ValidationOptions::simulation_duration is 0: the schedule's range (one
// period for a periodic schedule); for a non-periodic trajectory that ends at rest (speed,
// acceleration and, with an orientation, ω and α all <= 1e-9 in SI units at the schedule's end:
// "rest" ends, a line's quintic law) twice the range, the motion and then as long at rest, so the
// residual measure over the second half sees the settling after the motion (*rest_tail_s: that
// tail, 0 otherwise).
double DefaultSimulationDuration(const ScheduleData& data, const Trajectory& trajectory, double* rest_tail_s);

// Runs both simulations (on up to `threads` threads) into report->scheduled / uncontrolled,
// appends the simulation.* checks and, as notes, the max and mean EE errors per axis.
void CheckSimulation(const GainSchedule& schedule, const ValidationOptions& options, int threads,
                     ValidationReport* report);

}  // namespace cdpm::detail
