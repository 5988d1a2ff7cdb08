#pragma once
// The report's section for an example robot beyond the seed (docs/report-command.md): its stored
// schedule validated as `cdpm-design validate` does, and the figures the section shows.
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "cdpm/design/platform_study.h"
#include "cdpm/design/schedule_validation.h"

namespace cdpm {

struct RobotStudy {
  std::string robot_name;       // the schedule's robot
  std::string schedule_source;  // the schedule file
  std::string description;      // robot and trajectory, one sentence
  double participation_min = 0.0;  // π_min of the design record (the EE set) [-]
  double decay_min = 0.0;          // σ_min of the design record [1/s]
  double damping_target = 0.0;     // ζ limit of the validation [-]
  ScheduleScan scan;                        // ζ, σ at and between samples
  std::vector<ValidationCheck> validation;  // every check of the validation
  bool robustness = true;                   // the robustness variants were run
  std::optional<PlatformStudy> platform;    // a rigid platform's figures (robot version 2)
  std::string error;  // why there are no figures (the file could not be read or validated)
};

// Residual EE vibration (RMS of the EE error over the second half of the run, from rest) per axis
// [mm], read from the validation's simulation.residual_vibration_rms_{x,y,z} checks: the value is
// the run with the schedule, the limit the run without control. NaN where a check is missing.
Eigen::Vector3d ResidualWithSchedule(const RobotStudy& study);
Eigen::Vector3d ResidualWithoutControl(const RobotStudy& study);

// Reads the schedule at `path` (its own robot: only its integrity is checked), validates it with
// `options` (closed loop at and between samples, robustness, simulation), a rigid platform's with
// `platform_options` (default: `options`) and its PlatformStudy. Never throws for the schedule's
// own faults: an unreadable or invalid file gives a study whose `error` says why.
RobotStudy StudyStoredSchedule(const std::string& path, const ValidationOptions& options,
                               const std::optional<ValidationOptions>& platform_options = std::nullopt);

}  // namespace cdpm
