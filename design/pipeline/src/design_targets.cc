#include "cdpm/design/design_targets.h"

#include <algorithm>
#include <cmath>

#include "cdpm/design/number_format.h"
#include "cdpm/runtime/demand.h"
#include "cdpm/runtime/input_error.h"
#include "sample_plan.h"

namespace cdpm {
namespace {

std::string SampleAt(int k, double t) {
  return "sample " + std::to_string(k) + " (t = " + detail::TimeText(t) + " s)";
}

}  // namespace

DerivedTargets DeriveTargets(const std::vector<Modes>& modes, const std::vector<double>& times,
                             std::optional<double> participation_min) {
  CDPM_DEMAND(!modes.empty() && modes.size() == times.size());
  const int count = static_cast<int>(modes.size());
  DerivedTargets out;

  // The least, over the samples, of the largest EE participation of one sample's modes.
  double least_max = INFINITY;
  int least_at = 0;
  for (int k = 0; k < count; ++k) {
    const Eigen::VectorXd& pi = modes[k].ee_participation;
    const double largest = pi.size() > 0 ? pi.maxCoeff() : 0.0;
    if (!(largest > 0.0)) {
      throw InputError(detail::SampleLabel(k, times[k]) +
                       ": no open-loop mode moves the EE (every EE participation is 0), so no "
                       "EE-mode threshold exists");
    }
    if (largest < least_max) least_max = largest, least_at = k;
  }
  out.participation_min = std::min(kDefaultParticipationMin, 0.5 * least_max);
  if (participation_min) {
    out.participation_min = *participation_min;
    out.participation_reason = "participation_min = " + FormatSignificant(out.participation_min, 4) + " (given)";
  } else {
    out.participation_reason =
      "participation_min = " + FormatSignificant(out.participation_min, 4) +
      (out.participation_min == kDefaultParticipationMin ? " (the default): " : " (lowered): ") +
      "min(" + FormatSignificant(kDefaultParticipationMin, 4) +
      ", half the least largest open-loop EE participation, " + FormatSignificant(least_max, 4) +
      " at " + SampleAt(least_at, times[least_at]) + ")";
  }

  double lowest_hz = INFINITY;
  int lowest_at = 0;
  for (int k = 0; k < count; ++k) {
    const Modes& m = modes[k];
    for (int j = 0; j < m.frequencies_hz.size(); ++j) {
      if (m.ee_participation(j) < out.participation_min) continue;
      if (m.frequencies_hz(j) < lowest_hz) lowest_hz = m.frequencies_hz(j), lowest_at = k;
    }
  }
  if (std::isinf(lowest_hz)) {
    throw InputError("no open-loop mode of any sample has an EE participation >= participation_min " +
                     FormatSignificant(out.participation_min, 4) + ", so no sample has EE modes");
  }
  if (!(lowest_hz > 0.0)) {
    throw InputError(detail::SampleLabel(lowest_at, times[lowest_at]) +
                     ": the slowest open-loop EE mode has frequency " +
                     FormatSignificant(lowest_hz, 4) +
                     " Hz (the equilibrium is not stable), no decay floor can be derived");
  }
  const double omega = 2.0 * M_PI * lowest_hz;
  const double scaled = kDecayPerAngularFrequency * omega;
  out.decay_min = std::min(kDefaultDecayMin, scaled);
  out.decay_reason =
      "decay_min = " + FormatSignificant(out.decay_min, 4) + " 1/s" +
      (out.decay_min == kDefaultDecayMin ? " (the default): " : " (lowered): ") + "min(" +
      FormatSignificant(kDefaultDecayMin, 4) + " 1/s, " +
      FormatSignificant(kDecayPerAngularFrequency, 4) + " x the slowest open-loop EE mode's " +
      FormatSignificant(omega, 4) + " rad/s = " + FormatSignificant(scaled, 4) + " 1/s; " +
      FormatSignificant(lowest_hz, 4) + " Hz at " + SampleAt(lowest_at, times[lowest_at]) + ")";
  return out;
}

}  // namespace cdpm
