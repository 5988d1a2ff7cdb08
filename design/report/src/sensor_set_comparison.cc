#include "cdpm/design/sensor_set_comparison.h"

#include <cmath>

#include "cdpm/design/closed_loop.h"
#include "cdpm/design/gain_synthesis.h"
#include "cdpm/design/lqr_reference.h"
#include "cdpm/design/lyapunov.h"
#include "cdpm/design/number_format.h"
#include "cdpm/design/vibration_energy.h"
#include "cdpm/runtime/input_error.h"
#include "linear_response.h"

#include <unsupported/Eigen/MatrixFunctions>

namespace cdpm {

// The loop augmented with the three filter states: Σ∞ from A Σ + Σ Aᵀ + B Bᵀ = 0; over a window
// [0, T] from the structure at rest (Σ(0) = the filter's stationary σ² I only),
// Σ(t) = Σ∞ + e^{At} D e^{Aᵀt} with D = Σ(0) − Σ∞, whose mean is Σ∞ + (X − e^{AT} X e^{AᵀT}) / T,
// A X + X Aᵀ + D = 0.
Eigen::Vector3d GustRms(const Eigen::MatrixXd& F, const LinearModel& model, double rms, double corner_hz,
                        double window) {
  const int n = model.num_dofs(), ns = static_cast<int>(F.rows());
  const double a = 2.0 * M_PI * corner_hz;
  Eigen::MatrixXd aug = Eigen::MatrixXd::Zero(ns + 3, ns + 3);
  aug.topLeftCorner(ns, ns) = F;
  const Eigen::MatrixXd force_to_acceleration =  // M⁻¹ on the EE's three coordinates
      model.mass.ldlt().solve(Eigen::MatrixXd::Identity(n, n).middleCols(model.ee_dof, 3));
  aug.block(n, ns, n, 3) = force_to_acceleration;
  aug.bottomRightCorner(3, 3) = -a * Eigen::Matrix3d::Identity();
  Eigen::MatrixXd noise = Eigen::MatrixXd::Zero(ns + 3, ns + 3);
  noise.bottomRightCorner(3, 3) = 2.0 * a * rms * rms * Eigen::Matrix3d::Identity();
  const LyapunovSolver solver(aug);
  Eigen::MatrixXd sigma;
  if (!solver.ok() || !(solver.eigenvalues().real().maxCoeff() < 0.0) ||
      !solver.SolveControllability(noise, &sigma)) {
    return Eigen::Vector3d::Constant(NAN);
  }
  if (window > 0.0) {
    Eigen::MatrixXd d = -sigma, x;
    d.bottomRightCorner(3, 3) += rms * rms * Eigen::Matrix3d::Identity();
    if (!solver.SolveControllability(d, &x)) return Eigen::Vector3d::Constant(NAN);
    const Eigen::MatrixXd e = (aug * window).exp();
    sigma += (x - e * x * e.transpose()) / window;
  }
  Eigen::Vector3d out;
  for (int i = 0; i < 3; ++i) out[i] = 1e3 * std::sqrt(sigma(model.ee_dof + i, model.ee_dof + i));
  return out;
}

namespace {

SensorSetRow Row(const std::string& key, const std::string& label) {
  SensorSetRow row;
  row.key = key;
  row.label = label;
  return row;
}

// start_loop / hold_loop: the closed loops at the two points, in closed_loop.h's state.
void Measure(const Eigen::MatrixXd& start_loop, const NominalPoint& start, const Eigen::VectorXd& start_state,
             const Eigen::MatrixXd& hold_loop, const NominalPoint& hold, const Eigen::MatrixXd& impulse_states,
             const SensorSetComparisonOptions& o, SensorSetRow* row) {
  const double h = o.step;
  Eigen::Vector3d rms, peak, settling;
  detail::LinearResponse(start_loop, start_state, start.linear.ee_dof, h,
                         static_cast<int>(std::lround(o.start_horizon / h)), rms, peak, settling,
                         static_cast<int>(std::lround(o.residual_from / h)));
  row->start_residual_mm = rms;
  for (int axis = 0; axis < 3; ++axis) {
    detail::LinearResponse(hold_loop, o.impulse * impulse_states.col(axis), hold.linear.ee_dof, h,
                           static_cast<int>(std::lround(o.hammer_window / h)), rms, peak, settling);
    row->hammer_rms_mm[axis] = rms[axis];
    row->hammer_settling_s[axis] = settling[axis];
  }
  row->gust_rms_mm = GustRms(hold_loop, hold.linear, o.gust_rms, o.gust_corner_hz, o.gust_duration);
}

}  // namespace

SensorSetComparison CompareSensorSets(const NominalPoint& start, const Eigen::VectorXd& start_length_rate,
                                      const NominalPoint& hold, const ActuatorModel& actuator,
                                      const std::vector<SensorSet>& sets, const SensorSetComparisonOptions& o) {
  if (actuator.kind != ActuatorKind::kRate) {
    throw InputError("sensor-set comparison: needs the rate actuator (the tension weight of the start designs)");
  }
  SensorSetComparison out;
  VibrationWeights start_only;
  start_only.impulse_x = start_only.impulse_y = start_only.impulse_z = 0.0;
  const Eigen::VectorXd start_state =  // the robot at rest: Δẋ = −ẋ*
      -DisturbanceDirections(start.linear, actuator, start_only, start_length_rate).col(0);
  const VibrationLqrReference lqr_start = ComputeVibrationLqr(start.linear, actuator);
  const VibrationLqrReference lqr_hold = ComputeVibrationLqr(hold.linear, actuator);
  Eigen::MatrixXd a_start, b_start, a_hold, b_hold;
  OpenLoopPlant(start.linear, actuator, &a_start, &b_start);
  OpenLoopPlant(hold.linear, actuator, &a_hold, &b_hold);

  SensorSetRow none = Row("none", "no control (winches held)");
  Measure(a_start, start, start_state, a_hold, hold, lqr_hold.impulse_states, o, &none);
  // The held winches' offsets are integrators (λ = 0) that no force reaches: the gust's
  // covariance on the mechanical states alone.
  const int mech = 2 * hold.linear.num_dofs();
  none.gust_rms_mm =
      GustRms(a_hold.topLeftCorner(mech, mech), hold.linear, o.gust_rms, o.gust_corner_hz, o.gust_duration);
  out.rows.push_back(none);

  SensorSetRow lqr = Row("lqr", "full-state LQR, same winch rates (lqr_reference.h)");
  lqr.stable = lqr_start.lqr.solved() && lqr_hold.lqr.solved();
  lqr.start_status = lqr_start.lqr.solved() ? "solved" : lqr_start.lqr.message;
  lqr.hold_status = lqr_hold.lqr.solved() ? "solved" : lqr_hold.lqr.message;
  if (lqr.stable) {
    Measure(a_start - b_start * lqr_start.lqr.K, start, start_state, a_hold - b_hold * lqr_hold.lqr.K, hold,
            lqr_hold.impulse_states, o, &lqr);
  }
  out.rows.push_back(lqr);

  SynthesisOptions start_options;
  start_options.goal = SynthesisGoal::kMinVibration;
  start_options.damping_target = kMinVibrationDampingFloor;
  start_options.decay_min = kMinVibrationDecayFloor;
  start_options.nominal_length_rate = start_length_rate;
  start_options.vibration.tension = o.start_tension_weight;
  SynthesisOptions hold_options = start_options;
  hold_options.nominal_length_rate.resize(0);  // held: the impulses only
  hold_options.vibration.tension = 0.0;
  Gains start_tension_only, hold_tension_only;  // the richer sets start from them
  for (const SensorSet& sensors : sets) {
    const bool richer = sensors != SensorSet{};
    start_options.sensors = hold_options.sensors = sensors;
    const SynthesisResult at_start =
        SynthesizeGains(start.linear, actuator, start_options, richer ? &start_tension_only : nullptr);
    const SynthesisResult at_hold =
        SynthesizeGains(hold.linear, actuator, hold_options, richer ? &hold_tension_only : nullptr);
    if (!richer) start_tension_only = at_start.gains, hold_tension_only = at_hold.gains;
    SensorSetRow row = Row(sensors.ListName(), "min-vibration, " + sensors.ListName() + " (+ winch offsets)");
    row.start_status = ToString(at_start.status);
    row.hold_status = ToString(at_hold.status);
    row.start_min_ee_damping = at_start.figures.min_ee_damping;
    row.hold_min_ee_damping = at_hold.figures.min_ee_damping;
    row.stable = at_start.figures.stable && at_hold.figures.stable;
    Measure(ClosedLoopMatrix(start.linear, actuator, at_start.gains), start, start_state,
            ClosedLoopMatrix(hold.linear, actuator, at_hold.gains), hold, lqr_hold.impulse_states, o, &row);
    out.rows.push_back(row);
  }
  return out;
}

SensorSetComparison ComparePaperSensorSets(const FeModel& model, const Trajectory& circle,
                                           const Eigen::Vector3d& hold_point, IkMethod ik,
                                           const StructuralDamping& damping, const ActuatorModel& actuator,
                                           const SensorSetComparisonOptions& options) {
  const double dt = 1e-3;  // L̇_nom at the start, one-sided (the run starts there)
  const TrajectoryPoint p0 = circle.Evaluate(0.0), p1 = circle.Evaluate(dt);
  const NominalPoint start = ComputeNominalPoint(model, p0.position, p0.acceleration, ik, damping,
                                                 "sensor sets: the circle's start");
  const NominalPoint next = ComputeNominalPoint(model, p1.position, p1.acceleration, ik, damping,
                                                "sensor sets: the circle at t = 1 ms", &start.equilibrium);
  const NominalPoint hold = ComputeNominalPoint(model, hold_point, Eigen::Vector3d::Zero(), ik, damping,
                                                "sensor sets: the hold point");
  const std::vector<SensorSet> sets = {SensorSet{}, SensorSet{true, true, false}, SensorSet{true, false, true},
                                       SensorSet{true, true, true}};
  SensorSetComparison out =
      CompareSensorSets(start, (next.equilibrium.L - start.equilibrium.L) / dt, hold, actuator, sets, options);
  out.where = "linear model (beta = " + FormatSignificant(damping.beta, 3) + " s): start at rest at the circle's start, "
              "hammer and gust with the EE held at the centre";
  return out;
}

}  // namespace cdpm
