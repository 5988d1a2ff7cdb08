#include "robustness_variants.h"

#include <string>

#include "cdpm/design/number_format.h"
#include "validation_check.h"

namespace cdpm::detail {

std::vector<Variant> RobustnessVariants(const ScheduleData& data, const ValidationOptions& options) {
  std::vector<Variant> variants;
  if (!options.robustness) return variants;
  const ActuatorModel actuator{data.actuator, data.winch_lag};
  for (double sign : {-1.0, 1.0}) {
    if (options.ee_mass_variation == 0) break;
    Variant v{"", data.robot, actuator, false};
    v.robot.ee_mass *= 1 + sign * options.ee_mass_variation;
    v.name = "robust.ee_mass_" + std::string(sign < 0 ? "-" : "+") +
             FormatSignificant(100 * options.ee_mass_variation, 4) + "%";
    variants.push_back(v);
  }
  if (data.actuator == ActuatorKind::kRate) {
    for (double lag : options.winch_lags) {
      variants.push_back(Variant{"robust.winch_lag_" + FormatSignificant(1000 * lag, 4) + "ms", data.robot,
                                 ActuatorModel{data.actuator, lag}, false});
    }
  }
  if (options.element_factor > 1) {
    Variant v{"robust.elements_x" + std::to_string(options.element_factor), data.robot, actuator, false};
    v.robot.elements_per_cable *= options.element_factor;
    variants.push_back(v);
  }
  return variants;
}

void CheckRobustness(const GainSchedule& schedule, const EvaluationPoints& points,
                     const ValidationOptions& options, int threads, ValidationReport* report) {
  const ScheduleData& data = schedule.data();
  const ScheduleContext& context = report->context;
  // The samples and the midpoints between them (the middle one of the in-between points).
  std::vector<double> robust_points;
  for (std::size_t k = 0; k < points.s.size(); ++k) {
    const int j = static_cast<int>(k) % (options.points_between_samples + 1);
    if (points.at_sample[k] || j == (options.points_between_samples + 1) / 2) robust_points.push_back(points.s[k]);
  }
  // The refined-mesh variant costs ~(2n)³/n³ = 8 times more per point: it is checked at the
  // samples only (the interpolation between samples is covered by the nominal scan).
  std::vector<double> sample_points;
  for (const auto& sample : data.samples) sample_points.push_back(sample.s);
  const double robust_damping = options.robust_damping_fraction * context.targets.min_ee_damping;
  for (const Variant& v : RobustnessVariants(data, options)) {
    const bool refined = v.robot.elements_per_cable != data.robot.elements_per_cable;
    const std::vector<double>& where = refined ? sample_points : robust_points;
    const std::string robust_where =
        std::to_string(where.size()) + (refined ? " points (the samples)" : " points (samples + midpoints)");
    const Worst rw = WorstOf(ScanVariant(schedule, context, v, where, threads), where);
    const std::string model_note = "n = " + std::to_string(v.robot.elements_per_cable) + ", m = " +
                                   FormatSignificant(v.robot.ee_mass, 4) + " kg, tau = " +
                                   FormatSignificant(1000 * v.actuator.winch_lag, 4) + " ms; ";
    report->checks.push_back(MakeCheck(v.name + ".spectral_abscissa", rw.abscissa, CheckRelation::kLess, 0.0, "1/s",
                                       model_note + robust_where + ", worst " + Where(rw, rw.s_abscissa)));
    const bool lag = v.actuator.winch_lag > 0;
    report->checks.push_back(MakeCheck(
        v.name + ".min_ee_damping", rw.damping, CheckRelation::kGreaterEqual,
        lag ? options.lag_damping_floor : robust_damping, "",
        (lag ? std::string("floor for a lag inside the loop bandwidth")
             : FormatSignificant(options.robust_damping_fraction, 4) + " x the nominal limit") +
            ", worst " + Where(rw, rw.s_damping)));
  }
}

}  // namespace cdpm::detail
