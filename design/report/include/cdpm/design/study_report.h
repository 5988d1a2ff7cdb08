#pragma once
// The seed's study side by side with ours, as one self-contained HTML page
// (docs/report-command.md): nominal lengths and tensions along the trajectory (the seed's
// Figs 7–8), the EE vibration without control, with the seed's controller and with ours (Fig 9),
// the EE velocity error (Fig 10), the cable-1 midpoint vibration (Fig 11), the min EE damping along
// the trajectory, the comparison table with the seed's published figures, the validation, and a
// section per example robot beyond the seed (robot_study.h).
// The command `cdpm-design report` computes a StudyInputs; this renders it (no computation).
#include <string>
#include <vector>

#include <Eigen/Core>

#include "cdpm/design/robot_study.h"
#include "cdpm/design/scenario_study.h"
#include "cdpm/design/schedule_validation.h"
#include "cdpm/design/simulation.h"
#include "cdpm/runtime/robot_description.h"

namespace cdpm {

// The seed's published figures (its Section 5; our geometry assumptions differ, model.md §1).
struct SeedFigures {
  Eigen::Vector3d max_uncontrolled_mm{6.24, 10.5, 36.9};  // max |EE error| x, y, z, no control
  Eigen::Vector3d max_controlled_mm{4.4, 4.7, 31.4};      // with the seed's controller
  Eigen::Vector3d mean_reduction_percent{29.6, 54.6, 14.9};
};

// One simulated run of the study.
struct StudyRun {
  std::string label;  // legend text, e.g. "no control (massless IK)"
  std::string color;  // CSS colour of its lines
  bool dashed = false;
  SimulationResult result;
};

struct StudyInputs {
  RobotDescription robot;
  std::string trajectory_description;  // e.g. "circle R = 1 m, T = 10 s, centre (0, 0, 0)"
  std::string schedule_source;         // where our schedule came from (file or synthesized)
  std::vector<std::string> notes;      // assumptions and settings, one sentence each

  // Nominal configuration along the trajectory, K points: N × K matrices.
  std::vector<double> nominal_time;           // [s]
  Eigen::MatrixXd lengths_sag, lengths_massless;  // unstressed lengths [m]
  Eigen::MatrixXd tensions_sag, tensions_massless;  // EE-end tensions [N]

  // The runs. Reductions are computed against the uncontrolled run of the same IK.
  StudyRun uncontrolled_seed;  // no control, massless IK (the seed's set-up)
  StudyRun paper;              // the seed's controller (length actuator), massless IK
  StudyRun uncontrolled_ours;  // no control, sag-compensated IK
  StudyRun ours;               // our schedule (rate actuator), sag-compensated IK

  // Closed loop along s (validation scans): ours, and the seed's controller.
  ScheduleScan ours_scan;
  std::vector<double> paper_damping_s, paper_damping;
  double damping_target = 0.0;  // the limit the validation used

  // The scenario tables, spectra and the per-mode limit chart (scenario_study.h; empty: left out).
  ScenarioStudy scenarios;

  std::vector<ValidationCheck> validation;  // of our schedule
  std::vector<RobotStudy> robots;           // example robots beyond the seed, a section each
  std::vector<std::pair<std::string, double>> timings_s;  // stage, wall time [s]
};

// Percent reduction of `controlled` relative to `uncontrolled`, per axis: 100 (1 − c/u).
Eigen::Vector3d ReductionPercent(const Eigen::Vector3d& uncontrolled, const Eigen::Vector3d& controlled);

// The whole page (UTF-8). Runs without a recorded series are left out of the plots.
std::string RenderStudyReport(const StudyInputs& inputs, const SeedFigures& seed = {});

// The comparison figures as JSON: for each run its summary keys (simulation.h), the reductions
// of each controlled run against its uncontrolled one, the seed's figures, the validation result.
std::string StudySummaryJson(const StudyInputs& inputs, const SeedFigures& seed = {});

// Creates `directory` if needed and writes index.html (RenderStudyReport) and summary.json
// (StudySummaryJson) atomically. Returns the path of index.html.
std::string WriteStudyReport(const std::string& directory, const StudyInputs& inputs,
                             const SeedFigures& seed = {});

}  // namespace cdpm
