#include "cdpm/design/closed_loop_criteria.h"

#include "cdpm/design/number_format.h"
#include "cdpm/runtime/demand.h"

namespace cdpm {

std::vector<double> PointsBetween(double s0, double s1, int between) {
  CDPM_DEMAND(between >= 0);
  std::vector<double> points;
  if (s1 == s0) return points;
  for (int j = 1; j <= between; ++j) points.push_back(s0 + (s1 - s0) * j / (between + 1));
  return points;
}

bool MeetsStability(double spectral_abscissa) { return spectral_abscissa < 0.0; }

bool MeetsDamping(double min_ee_damping, const ClosedLoopTargets& targets) {
  return min_ee_damping >= targets.min_ee_damping * (1.0 - kTargetRelativeTolerance);
}

bool MeetsDecay(double min_ee_decay, const ClosedLoopTargets& targets) {
  return targets.min_ee_decay > 0.0
             ? min_ee_decay >= targets.min_ee_decay * (1.0 - kTargetRelativeTolerance)
             : min_ee_decay > 0.0;
}

std::string ClosedLoopShortfall(const ClosedLoopFigures& f, const ClosedLoopTargets& targets) {
  if (!MeetsStability(f.spectral_abscissa)) {
    return "not strictly stable (spectral abscissa " + FormatSignificant(f.spectral_abscissa, 3) +
           " 1/s)";
  }
  if (!MeetsDamping(f.min_ee_damping, targets)) {
    return "min EE damping " + FormatSignificant(f.min_ee_damping, 7) + " < " +
           FormatSignificant(targets.min_ee_damping, 7);
  }
  if (!MeetsDecay(f.min_ee_decay, targets)) {
    return "min EE decay " + FormatSignificant(f.min_ee_decay, 7) + " 1/s " +
           (targets.min_ee_decay > 0.0 ? "< " : "<= ") + FormatSignificant(targets.min_ee_decay, 7) +
           " 1/s";
  }
  return {};
}

}  // namespace cdpm
