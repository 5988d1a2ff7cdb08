// StudyPlatformSchedule (platform_study.h): the report's figures of a rigid-platform schedule.
#include "cdpm/design/platform_study.h"

#include <algorithm>
#include <cmath>

#include "cdpm/design/modal_analysis.h"
#include "cdpm/design/nominal_model.h"
#include "cdpm/design/trajectory_target.h"
#include "cdpm/runtime/gain_schedule.h"

namespace cdpm {
namespace {

constexpr std::size_t kFewestModes = 12;

// The scan's min EE σ at the sample s (the validation recomputes it there), NaN if absent.
double DecayAtSample(const ScheduleScan& scan, double s) {
  for (std::size_t k = 0; k < scan.s.size(); ++k) {
    if (scan.at_sample[k] && scan.s[k] == s) return scan.min_ee_decay[k];
  }
  return std::nan("");
}

}  // namespace

PlatformStudy StudyPlatformSchedule(const GainSchedule& schedule, const ValidationReport& report) {
  const ScheduleData& data = schedule.data();
  const ScheduleContext& context = report.context;
  PlatformStudy study;
  for (const ScheduleSample& sample : data.samples) {
    const double k_l_min = sample.K_L.size() ? sample.K_L.minCoeff() : 0.0;
    const double k_l_max = sample.K_L.size() ? sample.K_L.maxCoeff() : 0.0;
    study.samples.push_back({sample.s, sample.min_ee_damping, DecayAtSample(report.scan, sample.s),
                             sample.spectral_abscissa, sample.K_T.cwiseAbs().maxCoeff(), k_l_min, k_l_max});
  }
  const double middle = 0.5 * (data.s_min + data.s_max);
  const auto nearest = std::min_element(data.samples.begin(), data.samples.end(), [&](const auto& a, const auto& b) {
    return std::abs(a.s - middle) < std::abs(b.s - middle);
  });
  study.modes_s = nearest->s;
  const NominalModel model(data.robot);
  const NominalPoint point =
      model.Compute(TrajectoryTarget(context.trajectory, study.modes_s, data.robot), context.ik,
                    {context.structural_alpha, context.structural_beta}, "report: platform modes at s = " +
                                                                             std::to_string(study.modes_s) + " s");
  study.modes_position = point.ee_position();
  study.modes_rotation_vector = point.ee_rotation_vector();
  const Modes modes = ComputeModes(point.linear);
  std::size_t count = std::min<std::size_t>(kFewestModes, modes.frequencies_hz.size());
  for (Eigen::Index j = 0; j < modes.ee_participation.size(); ++j) {
    if (modes.ee_participation[j] >= context.targets.participation_min) count = std::max<std::size_t>(count, j + 1);
  }
  for (std::size_t j = 0; j < count; ++j) {
    const Eigen::Index i = static_cast<Eigen::Index>(j);
    study.frequencies_hz.push_back(modes.frequencies_hz[i]);
    study.participation.push_back(modes.ee_participation[i]);
    study.participation_rotational.push_back(modes.ee_participation_rotational[i]);
  }
  study.simulated = report.scheduled.time_reached > 0.0;
  study.uncontrolled = report.uncontrolled.summary;
  study.scheduled = report.scheduled.summary;
  return study;
}

}  // namespace cdpm
