#pragma once
// The report's figures for a rigid-platform schedule (robot version 2, issue 14 §6; docs/report-
// command.md, "Rigid platforms"): the open-loop modes at one pose of the trajectory with their
// translational and rotational participation, the schedule's figures per sample, and the runs
// with and without control as position [mm] and orientation [mrad] errors.
#include <Eigen/Core>
#include <vector>

#include "cdpm/design/schedule_validation.h"

namespace cdpm {

struct PlatformStudy {
  // The modes at the sample nearest the middle of the schedule's range (the trajectory's pose there
  // with its inertial terms, the schedule's IK): every mode up to the highest-frequency EE mode
  // (π ≥ π_min) or the first 12, ascending.
  double modes_s = 0.0;                                             // [s]
  Eigen::Vector3d modes_position = Eigen::Vector3d::Zero();         // G [m]
  Eigen::Vector3d modes_rotation_vector = Eigen::Vector3d::Zero();  // [rad]
  std::vector<double> frequencies_hz, participation, participation_rotational;
  // Per sample: s, the recorded min EE ζ and spectral abscissa, the recomputed min EE σ, and the
  // gains' range (max |K_T,ij| [(m/s)/N or m/N], K_L min and max [1/s]).
  struct Sample {
    double s, min_ee_damping, min_ee_decay, spectral_abscissa, k_t_max, k_l_min, k_l_max;
  };
  std::vector<Sample> samples;
  // The validation's nonlinear runs (zeros when not simulated).
  bool simulated = false;
  SimulationSummary uncontrolled, scheduled;
};

// From a validated platform schedule: `report` is ValidateSchedule's on `schedule`. Throws
// InputError when the pose of the modes cannot be solved (not expected: it is a design point).
PlatformStudy StudyPlatformSchedule(const GainSchedule& schedule, const ValidationReport& report);

}  // namespace cdpm
