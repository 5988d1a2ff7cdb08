#pragma once
// (c) of the validation (docs/validate-command.md): model errors the design did not see, each
// scanned like the nominal model but at its equilibrium under the schedule's L(s).
#include <vector>

#include "closed_loop_scan.h"

namespace cdpm::detail {

// EE mass × (1 ± variation), the winch lags (rate actuator only), elements per cable × factor;
// none when options.robustness is false.
std::vector<Variant> RobustnessVariants(const ScheduleData& data, const ValidationOptions& options);

// Scans every variant (the samples and the midpoints between them; the refined mesh at the
// samples only) and appends its spectral_abscissa and min_ee_damping checks to report->checks.
void CheckRobustness(const GainSchedule& schedule, const EvaluationPoints& points,
                     const ValidationOptions& options, int threads, ValidationReport* report);

}  // namespace cdpm::detail
