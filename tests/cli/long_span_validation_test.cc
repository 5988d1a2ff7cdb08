// `cdpm-design validate` on schedules/long-span.json: every check passes except the five named
// below, each with its measured value and reason (README "Beyond the seed"). The closed-loop
// targets it is checked against are the schedule's capped ones (docs/synthesis.md, "Targets the
// winches can reach").
#include <gtest/gtest.h>

#include "cli/validate_named_failures.h"

namespace cdpm {
namespace {

TEST(LongSpanValidation, PassesEveryCheckButTheNamedOnes) {
  cdpm::testing::ExpectEveryCheckButTheNamed(
      "long-span.json",
      {// The rate loop's leak (K_L >= 7 1/s) and the 0.2 Hz swing leave no phase margin for a
       // winch lag: measured +0.065 1/s (10 ms) and +0.35 1/s (20 ms); ζ 2e-4 against the 0.1 floor.
       "robust.winch_lag_10ms.spectral_abscissa", "robust.winch_lag_10ms.min_ee_damping",
       "robust.winch_lag_20ms.spectral_abscissa", "robust.winch_lag_20ms.min_ee_damping",
       // y is rounding (the line has no y motion): 9.3e-7 vs 2.9e-6 mm without control over the
       // default 80 s (the line, then 40 s at rest), 8.7e-7 vs 7.2e-7 mm over the line alone. x
       // passes over the default 80 s (6.04 vs 6.39 mm); over the line alone (--duration 40, the
       // default before 2026-12-22) it failed, 41.9 vs 41.0 mm: the heavy cables' quasi-static and
       // swing response to the motion, which tension feedback barely reaches (ζ ~3e-4).
       "simulation.residual_vibration_rms_y"});
}

}  // namespace
}  // namespace cdpm
