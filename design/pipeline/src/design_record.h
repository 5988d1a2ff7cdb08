#pragma once
// The typed design record of a schedule (ScheduleDesignRecord, docs/schedule-format.md "design"):
// what the schedule was designed for and how, so that validate, simulate and report never guess.
#include <string>

#include "cdpm/design/gain_synthesis.h"
#include "cdpm/design/inverse_kinematics.h"
#include "cdpm/design/trajectory.h"
#include "cdpm/runtime/gain_schedule.h"

namespace cdpm::detail {

// The record of a design along `trajectory` with `samples` samples and the nominal configuration
// of `ik`: the trajectory's JSON object in compact text, the names of `ik` and `structure`, the
// targets of `targets` (damping_target, decay_min, participation_min, gain_bound), `goal` (e.g.
// "max-damping", "baseline", "constant-gain") and `structural_damping` ("robot", "given",
// "assumed", "none").
ScheduleDesignRecord MakeDesignRecord(const Trajectory& trajectory, IkMethod ik, int samples,
                                      const std::string& goal, GainStructure structure,
                                      const SynthesisOptions& targets,
                                      const std::string& structural_damping);

}  // namespace cdpm::detail
