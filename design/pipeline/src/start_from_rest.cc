#include "cdpm/design/start_from_rest.h"

#include <cmath>
#include <cstdio>

#include "cdpm/design/start_transient.h"

namespace cdpm {

std::optional<StartFromRest> PredictStartFromRest(const FeModel& model, const Trajectory& trajectory,
                                                  IkMethod ik, const StructuralDamping& damping,
                                                  const ActuatorModel& actuator, const Gains& gains) {
  if (model.robot().platform.has_value() || actuator.kind != ActuatorKind::kRate) return std::nullopt;
  const TrajectoryPoint p0 = trajectory.Evaluate(0.0);
  if (p0.velocity.norm() == 0.0) return std::nullopt;
  // The rate of the nominal lengths as the winches' feed-forward starts them (the synthesis' and
  // start_transient_tension_test's forward difference).
  const double dt = 1e-3;
  const TrajectoryPoint p1 = trajectory.Evaluate(dt);
  const NominalPoint a = ComputeNominalPoint(model, p0.position, p0.acceleration, ik, damping, "the start (t = 0)");
  const NominalPoint b = ComputeNominalPoint(model, p1.position, p1.acceleration, ik, damping, "t = 1 ms",
                                             &a.equilibrium);
  StartFromRest out;
  out.speed = p0.velocity.norm();
  out.length_rate = (b.equilibrium.L - a.equilibrium.L) / dt;
  out.tension_ref = a.equilibrium.tension_ee_end;
  const StartTransientTensions with =
      PredictStartTransientTensions(a.linear, actuator, gains, out.length_rate, out.tension_ref);
  const int N = model.num_cables();
  const Gains zero{Eigen::MatrixXd::Zero(N, N), Eigen::VectorXd::Zero(N)};
  out.without_control =
      PredictStartTransientTensions(a.linear, actuator, zero, out.length_rate, out.tension_ref).min_tension;
  out.with_gains = with.min_tension;
  out.at_with_gains = with.at;
  out.with_gains.minCoeff(&out.worst);
  return out;
}

std::string StartFromRestWarning(const StartFromRest& start, double tension_min) {
  const int i = start.worst;
  if (!(start.with_gains[i] < tension_min)) return "";
  char line[640];
  std::snprintf(line, sizeof line,
                "a run from rest onto this trajectory (it starts at %.3g m/s) slacks cable %d: the linear start "
                "transient takes its EE-end tension from %.4g N to %.4g N at t = %.3g s with the gains "
                "(%.4g N without control), below T_min = %.4g N: the feed-forward pays it out at %.3g m/s "
                "while the EE is at rest; start the trajectory smoothly (a circle's ramp_time, waypoints' "
                "end_condition rest: docs/trajectory-format.md) or weigh the start's tensions (min-vibration "
                "--tension-weight: docs/synthesis.md, \"Slack at the start\")",
                start.speed, i, start.tension_ref[i], start.with_gains[i], start.at_with_gains[i],
                start.without_control[i], tension_min, std::abs(start.length_rate[i]));
  return line;
}

}  // namespace cdpm
