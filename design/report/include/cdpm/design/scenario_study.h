#pragma once
// The report's disturbance scenarios (docs/report-command.md "Scenarios", docs/model.md §11): for
// a list of controllers (no control, the seed's law, our max-damping schedule, and any further
// schedule as one more entry), nonlinear runs of a smooth start along the circle, a hammer test
// (an EE force impulse along x, y, z separately) with the EE held at the circle's centre and on the
// moving circle, a payload step and a gust at the centre, with the figures of the simulation's
// twin run (simulation.h: the vibration caused, its RMS, peak and settling time per axis) and their
// reductions against no control; the full-state LQR reference of the linear model for the held
// hammer; and the per-mode limits at the circle's start (mode_limits.h) for the limit chart.
// RunScenarioStudy computes; the report renders (study_report.h).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "cdpm/design/actuator_model.h"
#include "cdpm/design/fe_model.h"
#include "cdpm/design/gains.h"
#include "cdpm/design/mode_limits.h"
#include "cdpm/design/nominal_point.h"
#include "cdpm/design/power_spectrum.h"
#include "cdpm/design/sensor_set_comparison.h"
#include "cdpm/design/simulation.h"
#include "cdpm/design/trajectory.h"
#include "cdpm/runtime/gain_schedule.h"

namespace cdpm {

// One controller of the scenario table. The caller builds its schedules (the pipeline designs
// them; this layer only simulates). kNone needs none; a controller without the schedule of a
// scenario's trajectory is not run there, and the table says `missing_note`.
struct ScenarioController {
  std::string key;    // summary.json key, e.g. "none", "paper", "max_damping"
  std::string label;  // table and legend text
  std::string color;  // CSS colour of its lines
  bool dashed = false;
  ControllerKind kind = ControllerKind::kNone;
  IkMethod ik = IkMethod::kSag;                // nominal lengths of kNone and kPaper runs
  const GainSchedule* circle = nullptr;        // along the study's circle (not owned)
  const GainSchedule* smooth_start = nullptr;  // along the smooth-start circle
  const GainSchedule* hold = nullptr;          // the gains frozen about the hold point
  std::string missing_note;                    // why a schedule is absent
};

struct ScenarioStudyOptions {
  double impulse = 2.0;          // hammer J [N·s]
  double impulse_time = 1.0;     // t₀ of the hammer and of the payload step [s]
  double window = 10.0;          // hammer and payload: the run ends this long after t₀ [s]
  double payload_fraction = 0.2; // payload step dm = this × the EE mass
  double gust_rms = 5.0;         // [N] per axis
  double gust_corner_hz = 2.0;   // [Hz]
  double gust_duration = 60.0;   // [s]
  std::uint64_t gust_seed = 1;
  double smooth_start_duration = 0.0;  // [s]; 0: the smooth-start trajectory's duration
  double residual_from = 5.0;    // motion scenarios: residual RMS over t >= this [s]
  double output_interval = 0.005;  // [s] the recorded series (the figures use every control instant)
  double psd_segment = 10.0;     // [s] Welch segment (shorter runs: one segment)
  double psd_max_frequency_hz = 15.0;
  int threads = 2;               // simulations in parallel (results do not depend on it)

  void Validate() const;  // throws InputError naming the field
};

// The figures of one run of a scenario, per axis x, y, z [mm, s]. Disturbance scenarios: the
// vibration caused (SimulationSummary::caused_*): RMS over the window, peak, settling time.
// Motion scenarios (the start): rms = the EE error's residual RMS for t >= residual_from, peak =
// max |e| over the run, settling NaN. Reductions 100 (1 − c/u) against the row `reference`
// (the no-control row of the same scenario: its own reductions are 0).
struct ScenarioRow {
  std::string controller;  // ScenarioController::key, or "lqr" / "linear_none" (linear model)
  std::string label;
  bool ran = false;        // false: not run (note says why), figures NaN
  bool linear_model = false;  // a reference row of the linear model, not a nonlinear run
  std::string status;      // SimulationStatusName (twin status appended if it failed)
  std::string note;
  Eigen::Vector3d rms_mm = Eigen::Vector3d::Constant(NAN);
  Eigen::Vector3d peak_mm = Eigen::Vector3d::Constant(NAN);
  Eigen::Vector3d settling_s = Eigen::Vector3d::Constant(NAN);
  int reference = -1;      // index of the row the reductions are against (-1: none)
  Eigen::Vector3d rms_reduction_percent = Eigen::Vector3d::Constant(NAN);
  Eigen::Vector3d peak_reduction_percent = Eigen::Vector3d::Constant(NAN);
  int slack_events = 0;
  double min_tension_n = NAN;
  double winch_rate_peak_m_s = NAN;
};

// Per controller of a scenario, for the plots: the time and the error plotted (caused vibration,
// or the EE error of a motion scenario) [m], 3 × K, and the PSDs per axis.
struct ScenarioTrace {
  std::string label, color;
  bool dashed = false;
  std::vector<double> time;
  Eigen::Matrix3Xd error;
  std::vector<PowerSpectrum> psd;  // 3 (x, y, z) or empty
};

struct ScenarioResult {
  std::string key;    // summary.json key, e.g. "hammer_hold_x"
  std::string title;  // e.g. "hammer J = 2 N·s along x, EE held at the centre"
  bool motion = false;  // a motion scenario (no twin; EE error figures)
  int excited_axis = -1;  // the hammer's axis (plots and PSD of that axis), else -1
  std::vector<ScenarioRow> rows;
  std::vector<ScenarioTrace> traces;
};

// The full-state LQR reference (lqr_reference.h) for the hammer at a held point, on the linear
// model: the impulse J M⁻¹ e_axis released in ṡ = (A − B K) s, its EE displacement over the window
// at every control instant; and the same with no control (its reference).
struct LinearHammerReference {
  bool solved = false;
  std::string message;
  Eigen::Vector3d impulse_cost = Eigen::Vector3d::Constant(NAN);  // s₀ᵀ P s₀ per unit impulse
  double h2_cost = NAN;
  // [hammer axis] → figures of the EE displacement per axis (as ScenarioRow: rms, peak, settling).
  Eigen::Matrix3d rms_mm = Eigen::Matrix3d::Constant(NAN), peak_mm = Eigen::Matrix3d::Constant(NAN),
                  settling_s = Eigen::Matrix3d::Constant(NAN);
  Eigen::Matrix3d none_rms_mm = Eigen::Matrix3d::Constant(NAN), none_peak_mm = Eigen::Matrix3d::Constant(NAN),
                  none_settling_s = Eigen::Matrix3d::Constant(NAN);
  double structural_beta = 0.0;  // of the linear model [s]
};

// The limit chart's data at the circle's start (mode_limits.h), modes below its cap.
struct ModeLimitChart {
  std::string where;
  std::vector<ModeLimit> modes;
  std::vector<std::string> notes;
};

// The gain blocks of one controller's schedule along the circle (docs/report-command.md, "Gains"):
// the Frobenius norm's range over the samples per block (NaN: the schedule has no such block) and
// the extra sensors' blocks at the first sample.
struct GainBlockSummary {
  std::string label;    // the controller's
  std::string sensors;  // SensorSet::ListName of the schedule's set
  int samples = 0;
  Eigen::Vector2d k_t{NAN, NAN}, k_a{NAN, NAN}, k_v{NAN, NAN}, k_l{NAN, NAN};  // [min, max]
  Eigen::MatrixXd first_k_a, first_k_v;  // empty without the block
};

// The summary of `schedule`'s samples (the report's "Gains of the schedules").
GainBlockSummary SummariseGains(const std::string& label, const GainSchedule& schedule);

struct ScenarioStudy {
  std::vector<std::string> controllers;   // labels, in order
  std::vector<ScenarioResult> scenarios;  // in the order of the tables
  LinearHammerReference lqr;
  ModeLimitChart limits;
  std::vector<GainBlockSummary> gains;  // the controllers with a circle schedule, in order
  // Each sensor set's min-vibration design against the LQR bound on the linear model (rate only).
  SensorSetComparison sensor_sets;
  std::vector<std::string> notes;
  double wall_time_s = 0.0;
  bool empty() const { return scenarios.empty(); }
};

// Settling as the simulation measures it: the last sample where |e| > 5 % of max |e|, minus
// t.front() [s]; 0 when max |e| is 0. For the linear reference (exposed for tests).
double SettlingTime(const std::vector<double>& time, const std::vector<double>& error);

// 100 (1 − c/u) per axis.
Eigen::Vector3d ScenarioReduction(const Eigen::Vector3d& uncontrolled, const Eigen::Vector3d& controlled);

// Fills rows[i].*_reduction_percent from rows[rows[i].reference] (a row without a reference or
// whose reference did not run keeps NaN; so does an axis whose reference figure is at most 1e-6 of
// the reference's largest axis: not excited, its ratio is rounding).
void ComputeReductions(std::vector<ScenarioRow>* rows);

// A motion scenario's row from a run: residual RMS for t >= residual_from, max |e| (the series
// must be recorded).
ScenarioRow MotionRow(const std::string& key, const std::string& label, const SimulationResult& run,
                      double residual_from);

struct ScenarioStudyInputs {
  const FeModel* model = nullptr;
  Trajectory circle = PaperCircle();
  std::optional<Trajectory> smooth_start;  // the ramped circle (none: no smooth-start scenario)
  Eigen::Vector3d hold_point = Eigen::Vector3d::Zero();  // the circle's centre
  std::vector<ScenarioController> controllers;  // the first must be kNone (the reference)
  // The linear reference and the limit chart: the assumed structural damping, the actuator of the
  // schedule, its gains at the circle's start (limit chart), the start point's nominal data.
  StructuralDamping damping;
  ActuatorModel actuator;
  std::optional<Gains> start_gains;
  IkMethod ik = IkMethod::kSag;  // of the linear reference's nominal points
  double participation_min = 0.2;
  // Filled from the study's start-at-rest runs by the caller (MotionRow), shown first.
  std::vector<ScenarioRow> start_at_rest;
};

// Runs every scenario × controller (in parallel, options.threads), the LQR reference at the hold
// point and the mode limits at the circle's start. Throws InputError for invalid options or
// inputs (a first controller that is not kNone, a model missing).
ScenarioStudy RunScenarioStudy(const ScenarioStudyInputs& inputs, const ScenarioStudyOptions& options = {});

// summary.json's "scenarios" object (docs/report-command.md).
std::string ScenarioStudyJson(const ScenarioStudy& study);

}  // namespace cdpm
