#pragma once
// The interpolation tables of a validated schedule (ScheduleTables, gain_schedule.h): the packed
// knot values and, for the cubic methods, their slopes (PCHIP or the C2 spline).
#include "cdpm/runtime/gain_schedule.h"

namespace cdpm::detail {

// Packs every sample (and, for a periodic schedule that does not repeat its first sample at
// s_max, one extra knot there) and computes the slopes of the gain and the nominal rows with their
// own methods. `data` is already validated (>= 2 samples, s strictly increasing, sizes N).
ScheduleTables BuildScheduleTables(const ScheduleData& data);

// Throws InputError naming the sample when finite values would overflow during interpolation.
void RequireFiniteInterpolation(const ScheduleTables& tables, const ScheduleData& data);

}  // namespace cdpm::detail
