#pragma once
// (b) of the validation (docs/validate-command.md): the closed loop recomputed from scratch at the
// evaluation points along s, for the nominal model and, with the same scan, the robustness
// variants.
#include <limits>
#include <string>
#include <vector>

#include "cdpm/design/actuator_model.h"
#include "cdpm/design/closed_loop.h"
#include "cdpm/design/schedule_validation.h"

namespace cdpm::detail {

// Every sample and `between` points strictly between neighbours (and, for a periodic schedule,
// between the last sample and the period's end).
struct EvaluationPoints {
  std::vector<double> s;          // [s], increasing
  std::vector<bool> at_sample;    // s[k] is a sample of the schedule
};
EvaluationPoints SamplesAndBetween(const GainSchedule& schedule, int between);

// One evaluation point of the closed-loop scan.
struct PointResult {
  ClosedLoopFigures figures;
  double length_error = 0.0;  // max |L_interp − L_nominal| [m]
  std::string error;          // the IK or equilibrium failed here
};

// A model variant for (b) and (c).
struct Variant {
  std::string name;  // the checks' prefix
  RobotDescription robot;
  ActuatorModel actuator;
  bool recompute_ik = true;  // true: IK at p(s) (b); false: equilibrium under the schedule's L(s)
};

// Evaluates the closed loop at every s of `points` for one variant, split over `threads` in
// contiguous chunks (each warm-starts its solves from its previous point, so the results depend
// on the thread count only through the solvers' tolerances).
std::vector<PointResult> ScanVariant(const GainSchedule& schedule, const ScheduleContext& context,
                                     const Variant& variant, const std::vector<double>& points,
                                     int threads);

// The worst figures over a scan, with where they occur.
struct Worst {
  double abscissa = -std::numeric_limits<double>::infinity();
  double damping = std::numeric_limits<double>::infinity();
  double decay = std::numeric_limits<double>::infinity();
  double length_error = 0.0;
  double s_abscissa = 0, s_damping = 0, s_decay = 0, s_length = 0;
  std::string first_error;
  int failures = 0;
};
Worst WorstOf(const std::vector<PointResult>& results, const std::vector<double>& points);
// "at s = ... s", or how many points failed and the first failure.
std::string Where(const Worst& worst, double s);

// (b) on the nominal model: fills report->scan and appends the nominal.* and closed_loop.* checks.
void CheckNominalClosedLoop(const GainSchedule& schedule, const EvaluationPoints& points,
                            int between, int threads, ValidationReport* report);

}  // namespace cdpm::detail
