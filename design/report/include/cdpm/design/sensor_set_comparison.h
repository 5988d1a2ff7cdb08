#pragma once
// What each sensor set's static output feedback reaches of the full-state LQR bound on the
// vibration issue's targets (docs/synthesis.md, "Sensor sets against the LQR bound on the targets"),
// on the linear model (docs/model.md §4–6, §11), paper-case style:
//   start at rest  — at the circle's start (its centripetal acceleration): the state error of a robot
//                    at rest when the nominal lengths start at full speed, Δẋ = −ẋ* (vibration_energy.h);
//                    the EE displacement's RMS over t ∈ [residual_from, horizon] per axis;
//   hammer         — at the hold point: impulse J along each axis (Δẋ = J M⁻¹ e_axis); 10 s RMS of
//                    the displacement along the hit axis and its settling time (5 % of the peak);
//   gust           — at the hold point: the expected RMS per axis over the run's 60 s of the EE
//                    displacement under independent Ornstein–Uhlenbeck forces per axis (RMS σ,
//                    corner f_c), the structure at rest at t = 0, from the Lyapunov equations of the
//                    loop augmented with the filter (the expectation of the nonlinear run's figure;
//                    without control the EE modes' ζ ≈ 1e-4 keep it far from stationary).
// Rows: no control (winches held), the full-state LQR of the same winch rates (lqr_reference.h,
// its default weights), and one min-vibration design per sensor set at each point (the start's
// with the start direction and its tension weight; the hold point's with the impulses), the
// richer sets started from the EE-tension design. Rate actuator only.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "cdpm/design/actuator_model.h"
#include "cdpm/design/fe_model.h"
#include "cdpm/design/gains.h"
#include "cdpm/design/nominal_point.h"
#include "cdpm/design/trajectory.h"

namespace cdpm {

struct SensorSetComparisonOptions {
  double impulse = 2.0;          // hammer J [N·s]
  double hammer_window = 10.0;   // [s]
  double start_horizon = 10.0;   // [s]
  double residual_from = 5.0;    // [s]
  double gust_rms = 5.0;         // [N] per axis
  double gust_corner_hz = 2.0;   // [Hz]
  // [s]: the expected RMS over [0, T] of a run that starts with the structure at rest and the
  // force stationary (the simulation's gust); 0: the stationary RMS (T → ∞).
  double gust_duration = 60.0;
  double start_tension_weight = 6e-4;  // w_T [m/N] of the start designs (synthesize's default)
  double step = 1e-3;            // [s] of the exact discretisation
};

struct SensorSetRow {
  std::string key;    // "none", "lqr", or the sensor set's list name (SensorSet::ListName)
  std::string label;
  // The designs' outcomes at the start and at the hold point ("converged", ...; "" for none / lqr),
  // the full model's min EE ζ and whether the closed loop is strictly stable.
  std::string start_status, hold_status;
  double start_min_ee_damping = NAN, hold_min_ee_damping = NAN;
  bool stable = true;
  Eigen::Vector3d start_residual_mm = Eigen::Vector3d::Constant(NAN);
  Eigen::Vector3d hammer_rms_mm = Eigen::Vector3d::Constant(NAN);      // along the hit axis
  Eigen::Vector3d hammer_settling_s = Eigen::Vector3d::Constant(NAN);
  Eigen::Vector3d gust_rms_mm = Eigen::Vector3d::Constant(NAN);        // NaN when not stable
};

struct SensorSetComparison {
  std::vector<SensorSetRow> rows;  // none, lqr, then the sets in order
  std::string where;               // the two points and the damping, one line
};

// Per axis, the RMS [mm] of the EE displacement of ṡ = F s + G f under three independent
// Ornstein–Uhlenbeck forces on the EE, ḟ = −a f + √(2a) σ ξ (a = 2π f_c, σ [N] per axis): its
// expectation over [0, window] from the structure at rest with the force stationary, or with
// window = 0 the stationary RMS. F in closed_loop.h's state ([Δx; Δẋ] first, then any winch
// states), G = [0; M⁻¹ E_EE; 0]. NaN when the loop is not strictly stable.
Eigen::Vector3d GustRms(const Eigen::MatrixXd& F, const LinearModel& model, double rms, double corner_hz,
                        double window);

// start / hold: the nominal points (ComputeNominalPoint, with the design's assumed damping);
// start_length_rate: L̇_nom at the start [m/s]. Throws InputError for a non-rate actuator.
SensorSetComparison CompareSensorSets(const NominalPoint& start, const Eigen::VectorXd& start_length_rate,
                                      const NominalPoint& hold, const ActuatorModel& actuator,
                                      const std::vector<SensorSet>& sets,
                                      const SensorSetComparisonOptions& options = {});

// The report's call: the paper circle's start and the hold point, on `model` with `damping` and
// `ik`; the sets EE tension, + anchor tension, + EE velocity, all three.
SensorSetComparison ComparePaperSensorSets(const FeModel& model, const Trajectory& circle,
                                           const Eigen::Vector3d& hold_point, IkMethod ik,
                                           const StructuralDamping& damping, const ActuatorModel& actuator,
                                           const SensorSetComparisonOptions& options = {});

}  // namespace cdpm
