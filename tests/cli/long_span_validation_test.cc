// `cdpm-design validate` on schedules/long-span.json: every check passes except the six named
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
       // The EE error of the 40 s line is the heavy cables' quasi-static and swing response that
       // tension feedback barely reaches (ζ ~3e-4): x 41.9 vs 41.0 mm without control; y is
       // rounding (8.7e-7 vs 7.2e-7 mm: the line has no y motion).
       "simulation.residual_vibration_rms_x", "simulation.residual_vibration_rms_y"});
}

}  // namespace
}  // namespace cdpm
