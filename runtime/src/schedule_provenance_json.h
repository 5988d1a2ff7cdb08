#pragma once
// The "provenance" object of both schedule files (docs/schedule-format.md): how the time schedule's
// reader (gain_schedule_reader.cc) and the workspace schedule's (workspace_schedule_reader.cc)
// read it. Types only; FromData checks the rules.
#include "cdpm/runtime/gain_schedule.h"
#include "json/json_field.h"

namespace cdpm::detail {

// Every field optional: goal, solver, tool_version, date (strings), structural_damping {alpha,
// beta} (>= 0), elements_per_cable (integer >= 0), extras (an object of strings).
ScheduleProvenance ParseProvenance(const JsonField& f);

}  // namespace cdpm::detail
