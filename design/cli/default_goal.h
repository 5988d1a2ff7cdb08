#pragma once
// The goal of `synthesize` without --goal (docs/synthesize-command.md, "The default goal"), shared
// with the report, which marks the default design's column.
#include "cdpm/design/gain_synthesis.h"

namespace cdpm::cli {

// Along a point-mass robot's trajectory: min-vibration, which on the paper case beats max-damping on
// 14 of the 15 figures of issue 10 §6 and passes every validate check.
inline constexpr SynthesisGoal kDefaultTrajectoryGoal = SynthesisGoal::kMinVibration;

// max-damping where min-vibration's advantage has not been measured: workspace schedules, rigid
// platforms, and the baseline's 1-D scan (the plain reference).
inline SynthesisGoal DefaultGoal(bool workspace, bool platform, bool baseline) {
  return workspace || platform || baseline ? SynthesisGoal::kMaxDamping : kDefaultTrajectoryGoal;
}

}  // namespace cdpm::cli
