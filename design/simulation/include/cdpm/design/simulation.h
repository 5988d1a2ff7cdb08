#pragma once
// The nonlinear FE model in time with a vibration controller from the runtime library
// (docs/model.md §8, docs/simulate-command.md).
//
// Unstressed lengths L(t) = L_nom(s(t)) + ΔL(t), s = t (the schedules' variable "time").
//  - L_nom: from the gain schedule (controller kSchedule), otherwise from the inverse kinematics
//    of `options.ik` sampled along the trajectory and interpolated (cubic Hermite).
//  - ΔL: the winch state driven by cdpm::runtime::VibrationController (loaded, evaluated and
//    stepped through the runtime's public API exactly as a real controller is), called at
//    `control_rate` with the measured EE-end tensions; its command is held (zero-order hold) and
//    passes the winch's first-order lag τ (integrated exactly over each control period):
//      rate actuator:   τ ṙ + r = u, ΔL̇ = r   (u: commanded rate [m/s])
//      length actuator: τ ΔL̇ + ΔL = u                      (u: commanded offset [m])
//    (τ = 0: r = u, resp. ΔL = u at the control instant.)
//  - The FE model: M(L) ẍ + C_d ẋ = F(x, L) (model.md §2, Rayleigh C_d = α M + β K(x));
//    slack elements carry zero tension (the model's element law); the simulation keeps going and
//    counts every taut → slack transition of an element.
//
// Integrators:
//  - kGeneralizedAlpha (default): Chung & Hulbert (1993), spectral radius at infinity ρ∞,
//    second-order accurate, Newton iterations on the sparse tangent (pattern analysed once).
//  - kRk4: classical explicit Runge–Kutta with a step below its stability limit on the model's
//    highest frequency (Gershgorin bound), for cross-checking.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "cdpm/design/disturbance.h"
#include "cdpm/design/fe_model.h"
#include "cdpm/design/inverse_kinematics.h"
#include "cdpm/design/platform_model.h"
#include "cdpm/design/trajectory.h"
#include "cdpm/runtime/gain_schedule.h"
#include "cdpm/runtime/workspace_schedule.h"

namespace cdpm {

enum class IntegratorKind { kGeneralizedAlpha, kRk4 };
enum class StartState { kRest, kMoving };
enum class ControllerKind { kNone, kPaper, kSchedule };

const char* IntegratorKindName(IntegratorKind kind);  // "generalized-alpha", "rk4"
const char* StartStateName(StartState start);          // "rest", "moving"
const char* ControllerKindName(ControllerKind kind);   // "none", "paper", "schedule"

struct SimulationOptions {
  double duration = 0.0;         // [s]; 0: the trajectory's duration (one period for the circle)
  double control_rate = 1000.0;  // [Hz] controller calls, zero-order hold in between
  int steps_per_control_period = 1;  // implicit step h = 1 / (control_rate · this)
  IntegratorKind integrator = IntegratorKind::kGeneralizedAlpha;
  double rho_inf = 0.5;          // ρ∞ ∈ [0, 1] of generalised-α (1: no numerical damping;
                                 // 0.5: robust with slack at n = 40, see docs/simulate-command.md)
  double rk4_step_safety = 0.5;  // RK4 step = safety · 2.78 / ω_max (ω_max: Gershgorin bound)
  StartState start = StartState::kRest;  // rest: static equilibrium under L(0), ẋ = 0
  IkMethod ik = IkMethod::kSag;  // nominal lengths for kNone and kPaper
  double winch_lag = -1.0;       // τ [s]; < 0: the schedule's (0 without a schedule)
  double ik_sample_interval = 0.02;  // [s] spacing of the IK table of L_nom (kNone, kPaper)
  int newton_max_iterations = 30;    // per implicit step
  int max_step_halvings = 6;         // a step whose Newton fails is retried as two halves, down
                                     // to h / 2^this (non-smooth slack transitions)
  double newton_tolerance = 1e-10;   // [m] max |Newton correction| of a position
  double output_interval = 0.0;      // [s] time-series spacing; 0: every control period
  bool record_series = true;         // false: summary only (benchmarks)
  // Disturbances on the EE (disturbance.h, docs/model.md §11). Non-empty: Simulate also runs the
  // undisturbed twin (same trajectory, controller, start and robot) and reports the vibration
  // the disturbances caused (SimulationSummary::caused_*).
  std::vector<Disturbance> disturbances;
  int twin_threads = 2;              // the disturbed run and its twin in parallel (1: in turn)

  void Validate() const;  // throws InputError naming the field, value and rule
};

// The controller the simulated machine runs.
//  kNone: ΔL ≡ 0.
//  kPaper: the seed's static tension feedback, a kLength schedule (ΔL = −K_T(s) ΔT), typically
//          designed by the `length` synthesis; nominal lengths from options.ik.
//  kSchedule: any schedule (rate or length); nominal lengths from the schedule. With `workspace`
//             instead of `schedule`: the workspace schedule evaluated at the commanded position
//             and acceleration p(t), p̈(t) every control period (docs/model.md §10); the
//             trajectory must stay inside its region (sampled every ms before the run; InputError
//             naming the first point and time outside).
struct SimulationController {
  ControllerKind kind = ControllerKind::kNone;
  const GainSchedule* schedule = nullptr;  // required for kPaper and kSchedule; not owned
  const WorkspaceSchedule* workspace = nullptr;  // kSchedule only, instead of schedule; not owned
};

// An explicit initial state (replaces options.start when given), e.g. a perturbation along a
// mode. Sizes: x, v ndof [m, m/s]; delta_length, winch_rate N [m, m/s] (empty: zeros).
struct SimulationInitialState {
  Eigen::VectorXd x, v;
  Eigen::VectorXd delta_length, winch_rate;
};

// Sampled every output_interval, K samples (the first at t = 0). N cables.
struct SimulationSeries {
  std::vector<double> time;                 // K [s]
  Eigen::Matrix3Xd ee_position;             // 3 × K [m], world frame
  Eigen::Matrix3Xd ee_desired;              // 3 × K [m], p(t) of the trajectory
  Eigen::Matrix3Xd ee_velocity;             // 3 × K [m/s]
  Eigen::Matrix3Xd ee_velocity_desired;     // 3 × K [m/s]
  // Middle of cable 1 minus the middle of its chord (anchor → EE), in the cable's local frame:
  // (axial along the chord, lateral = horizontal ⟂ chord, normal = axial × lateral, upward).
  Eigen::Matrix3Xd cable1_midpoint;         // 3 × K [m]
  // A rigid platform only (0 columns for a point mass): the rotation vector of R (body → world)
  // and the orientation error, the rotation vector of R_desᵀ R (docs/model.md §9), 3 × K [rad].
  Eigen::Matrix3Xd ee_rotation_vector;
  Eigen::Matrix3Xd ee_orientation_error;
  Eigen::MatrixXd tension_ee_end;           // N × K [N], last element of each cable
  Eigen::MatrixXd tension_min;              // N × K [N], min over the cable's elements
  Eigen::MatrixXd length_nominal;           // N × K [m], L_nom(s(t))
  Eigen::MatrixXd delta_length;             // N × K [m], ΔL
  Eigen::MatrixXd winch_rate;               // N × K [m/s], ΔL̇
  Eigen::MatrixXd command;                  // N × K, held controller output [m/s] rate, [m] length
  // With disturbances: the EE position minus the undisturbed twin's at the same instant, 3 × K
  // [m] (NaN after the twin stopped); empty without disturbances.
  Eigen::Matrix3Xd caused;
};

enum class SimulationStatus {
  kCompleted,
  kNewtonFailure,
  kNonFinite,
  kDiverged,  // an element tension beyond kDivergedTensionFactor · tension_max (numerical blow-up)
};
// A tension this many times the robot's T_max ends the run as kDiverged.
constexpr double kDivergedTensionFactor = 100.0;
const char* SimulationStatusName(SimulationStatus status);  // "completed", "newton-failure", ...
// The inverse of SimulationStatusName; throws InputError for an unknown name.
SimulationStatus SimulationStatusFromName(const std::string& name);

struct SimulationSummary {
  // EE position error e = x_EE − p(t) per axis x, y, z: max |e|, mean |e|, RMS [mm].
  Eigen::Vector3d ee_error_max_mm = Eigen::Vector3d::Zero();
  Eigen::Vector3d ee_error_mean_mm = Eigen::Vector3d::Zero();
  Eigen::Vector3d ee_error_rms_mm = Eigen::Vector3d::Zero();
  // EE velocity error ẋ_EE − ṗ(t) per axis [mm/s].
  Eigen::Vector3d ee_velocity_error_max_mm_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d ee_velocity_error_mean_mm_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d ee_velocity_error_rms_mm_s = Eigen::Vector3d::Zero();
  // A rigid platform (platform = true): the orientation error, the rotation vector of R_desᵀ R
  // per component x, y, z: max |·|, mean |·|, RMS [mrad] (zeros for a point mass).
  bool platform = false;
  Eigen::Vector3d ee_orientation_error_max_mrad = Eigen::Vector3d::Zero();
  Eigen::Vector3d ee_orientation_error_mean_mrad = Eigen::Vector3d::Zero();
  Eigen::Vector3d ee_orientation_error_rms_mrad = Eigen::Vector3d::Zero();
  // Cable-1 midpoint displacement (series.cable1_midpoint), per local axis: max |·| and the
  // peak-to-peak range (the static sag removed) [mm].
  Eigen::Vector3d cable1_midpoint_max_mm = Eigen::Vector3d::Zero();
  Eigen::Vector3d cable1_midpoint_range_mm = Eigen::Vector3d::Zero();
  // Every element's tension of each cable over the run (N entries) [N]; 0 = a slack element.
  Eigen::VectorXd tension_min_n, tension_max_n;
  double min_tension_n = 0.0;  // min over all cables [N]
  int slack_events = 0;        // taut → slack transitions of any element, whole run
  std::vector<int> slack_events_per_cable;  // N
  std::vector<int> slack_cables;            // indices (0-based) of cables that went slack
  // Winch effort: peak |command| (held output: [m/s] rate, [m] length), peak |ΔL| [m] and
  // peak |ΔL̇| [m/s] over cables and time.
  double winch_command_peak = 0.0;
  double winch_offset_peak_m = 0.0;
  double winch_rate_peak_m_s = 0.0;
  // Run.
  std::string controller, integrator, start, ik;  // names (ControllerKindName, ...)
  std::optional<ActuatorKind> actuator;            // empty: no controller
  SimulationStatus status = SimulationStatus::kCompleted;  // as SimulationStatusName in JSON
  std::string message;                                     // the failure (empty: completed)
  double rho_inf = 0.0, control_rate_hz = 0.0;
  int elements_per_cable = 0;
  double duration_s = 0.0, time_step_s = 0.0, winch_lag_s = 0.0;
  int steps = 0;
  long newton_iterations = 0;  // total (implicit integrator)
  long factorizations = 0;     // Jacobian factorisations, total (modified Newton)
  int max_newton_iterations = 0;  // worst step
  int step_subdivisions = 0;      // implicit steps retried as two halves (Newton failed)
  double wall_time_s = 0.0;       // the integration loop (setup excluded; see setup_time_s)
  double setup_time_s = 0.0;      // IK table, initial equilibrium, factorisation analysis
  double real_time_factor = 0.0;  // duration_s / wall_time_s
  double loop_cpu_time_s = 0.0;   // the integration loop's CPU time (this thread; benchmarks, not
                                  // written to summary.json)
  // Disturbances (docs/model.md §11, docs/simulate-command.md "Disturbances"); empty: none, no
  // twin run, and none of the fields below is written. The vibration caused e_c(t) = x_EE(t) −
  // x_EE,twin(t) per axis over the window t ∈ [window_start, end] at the control instants:
  // RMS and peak |e_c| [mm]; settling time = (the last instant with |e_c − e_f| > 5 % of the
  // axis' peak of |e_c − e_f|) − window_start [s], e_f the final value: 0, or with a payload step
  // the mean of e_c over the window's last second (last tenth if the window is shorter than
  // 10 s), the new static deflection. 0 for an axis not excited (its peak <= 1e-6 × the largest
  // axis'). Settled: the settling time ends before that last second.
  std::vector<std::string> disturbances;  // the specs, e.g. "impulse:2,x,1"
  double disturbance_window_start_s = 0.0, disturbance_window_end_s = 0.0;
  Eigen::Vector3d caused_rms_mm = Eigen::Vector3d::Zero();
  Eigen::Vector3d caused_peak_mm = Eigen::Vector3d::Zero();
  Eigen::Vector3d caused_settling_time_s = Eigen::Vector3d::Zero();
  std::vector<bool> caused_settled;  // 3
  SimulationStatus twin_status = SimulationStatus::kCompleted;
  std::string twin_message;
  long twin_factorizations = 0;  // the twin run's (not written to summary.json)
};

struct SimulationResult {
  SimulationStatus status = SimulationStatus::kCompleted;
  std::string message;      // empty when completed; else what failed, at which time
  double time_reached = 0;  // [s] the last completed step
  SimulationSeries series;  // empty when !options.record_series
  SimulationSummary summary;
};

// Runs the simulation. Throws InputError for invalid options, a controller without its
// schedule, a schedule whose robot or cable count does not match the model, an unreachable
// start. A failure during integration is a status (with the series up to that time).
SimulationResult Simulate(const FeModel& model, const Trajectory& trajectory,
                          const SimulationController& controller,
                          const SimulationOptions& options = {},
                          const SimulationInitialState* initial_state = nullptr);

// The same for a robot with a rigid platform (robot file version 2, docs/model.md §9): the
// Newton–Euler dynamics of the platform on the FE cables (generalised-α only; its rotation update
// stays on SO(3), time_integration.h), the nominal lengths of options.ik at the trajectory's poses
// (position and orientation, with ω and α), the EE errors of G and the orientation error. State
// convention of `initial_state`: x = [interior nodes; p (G) [m]; φ [rad], R = exp([φ]×)],
// v = [node velocities; ṗ [m/s]; ω (world frame) [rad/s]]. Throws InputError also for the RK4
// integrator and for the consistent mass model (not simulated for a platform).
SimulationResult Simulate(const PlatformModel& model, const Trajectory& trajectory,
                          const SimulationController& controller,
                          const SimulationOptions& options = {},
                          const SimulationInitialState* initial_state = nullptr);

// summary.json: the keys of docs/simulate-command.md (ee_error_max_mm [3], ..., wall_time_s).
std::string SimulationSummaryToJson(const SimulationSummary& summary);
// The time series as CSV: a header line, then one row per sample (columns in the docs).
std::string SimulationSeriesToCsv(const SimulationSeries& series);
// Creates `directory` and writes <directory>/timeseries.csv and <directory>/summary.json, each
// atomically (a temporary file renamed into place). Throws InputError when it cannot.
void WriteSimulationFiles(const SimulationResult& result, const std::string& directory);

}  // namespace cdpm
