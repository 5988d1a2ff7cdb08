#include "cdpm/design/robot_study.h"

#include <cmath>
#include <exception>
#include <filesystem>

#include "cdpm/design/number_format.h"
#include "cdpm/runtime/gain_schedule.h"

namespace cdpm {
namespace {

Eigen::Vector3d ResidualFigure(const RobotStudy& study, bool with_schedule) {
  Eigen::Vector3d out = Eigen::Vector3d::Constant(std::nan(""));
  const char* axes[] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    const std::string name = std::string("simulation.residual_vibration_rms_") + axes[i];
    for (const ValidationCheck& c : study.validation) {
      if (c.name == name) out[i] = with_schedule ? c.value : c.limit;
    }
  }
  return out;
}

std::string Describe(const ScheduleData& data, const ScheduleContext& context) {
  const RobotDescription& r = data.robot;
  std::string text = std::to_string(r.num_cables()) + (r.platform ? " cables, rigid platform m = " : " cables, m = ") + FormatSignificant(r.ee_mass, 4) +
                     " kg, n = " + std::to_string(r.elements_per_cable) + " elements per cable, tension limits [" +
                     FormatSignificant(r.tension_min, 4) + ", " + FormatSignificant(r.tension_max, 4) +
                     "] N; trajectory " + context.trajectory.name() + " (" +
                     (context.trajectory.periodic() ? "periodic" : "rest to rest") + ", " +
                     FormatSignificant(context.trajectory.duration(), 4) + " s), " +
                     std::to_string(data.samples.size()) + " samples, " + IkMethodName(context.ik) + " IK";
  return text;
}

}  // namespace

Eigen::Vector3d ResidualWithSchedule(const RobotStudy& study) { return ResidualFigure(study, true); }
Eigen::Vector3d ResidualWithoutControl(const RobotStudy& study) { return ResidualFigure(study, false); }

RobotStudy StudyStoredSchedule(const std::string& path, const ValidationOptions& options,
                               const std::optional<ValidationOptions>& platform_options) {
  RobotStudy study;
  study.schedule_source = path;
  if (!std::filesystem::exists(path)) {
    study.error = path + " does not exist (`make schedules` makes the example robots' schedules; "
                  "one whose synthesis fails is not stored: README \"Beyond the seed\")";
    return study;
  }
  try {
    const std::string text = ReadScheduleFile(path);
    const ValidationCheck fingerprint = CheckScheduleFingerprint(text, nullptr);
    const GainSchedule schedule = ParseGainSchedule(text, path);
    study.robot_name = schedule.data().robot.name;
    const bool platform = schedule.data().robot.platform.has_value();
    const ValidationOptions& used = platform && platform_options ? *platform_options : options;
    ValidationReport report = ValidateSchedule(schedule, used);
    study.robustness = used.robustness;
    if (platform) study.platform = StudyPlatformSchedule(schedule, report);
    study.description = Describe(schedule.data(), report.context);
    study.participation_min = report.context.targets.participation_min;
    study.decay_min = report.context.targets.min_ee_decay;
    study.damping_target = report.context.targets.min_ee_damping;
    study.scan = std::move(report.scan);
    study.validation.push_back(fingerprint);
    for (ValidationCheck& c : report.checks) study.validation.push_back(std::move(c));
  } catch (const std::exception& e) {
    study.error = e.what();
  }
  return study;
}

}  // namespace cdpm
