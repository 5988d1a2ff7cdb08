#pragma once
// Does a run from rest onto this trajectory slack a cable? (docs/synthesis.md, "Slack at the
// start"). `validate` and `simulate --start rest` start the EE at rest at the static equilibrium
// of the trajectory's start point; where the trajectory starts moving (the bare circle: Rω from
// t = 0), the winches' feed-forward pays cables out while the EE is still at rest, and a stiff
// cable can lose its tension within milliseconds, before the gains act (three-cable: 5 ms). The
// sure remedy is the trajectory's (a smooth start: docs/trajectory-format.md). Point-mass robots,
// rate actuator; the linear start transient (start_transient.h) at s = 0 with the given gains
// and without control.
#include <optional>
#include <string>

#include <Eigen/Core>

#include "cdpm/design/actuator_model.h"
#include "cdpm/design/fe_model.h"
#include "cdpm/design/gains.h"
#include "cdpm/design/inverse_kinematics.h"
#include "cdpm/design/nominal_point.h"
#include "cdpm/design/trajectory.h"

namespace cdpm {

struct StartFromRest {
  double speed = 0.0;               // |ṗ(0)| [m/s]
  Eigen::VectorXd length_rate;      // L̇_nom(0) [m/s], forward difference over 1 ms
  Eigen::VectorXd tension_ref;      // the EE-end tensions of the start point's nominal [N]
  Eigen::VectorXd with_gains;       // min of the linear start transient's EE-end tension [N]
  Eigen::VectorXd without_control;  // the same with zero gains [N]
  Eigen::VectorXd at_with_gains;    // the time of each minimum [s]
  int worst = 0;                    // the cable of the lowest with_gains
};

// Empty when the trajectory starts at rest (ṗ(0) = 0), the robot is a rigid platform or the
// actuator is not rate; else the figures above. Throws InputError from the IK (the start point).
std::optional<StartFromRest> PredictStartFromRest(const FeModel& model, const Trajectory& trajectory,
                                                  IkMethod ik, const StructuralDamping& damping,
                                                  const ActuatorModel& actuator, const Gains& gains);

// One line when the prediction takes a cable below the robot's T_min with the gains, naming the
// cable, its figures with and without control, and the remedy; empty otherwise.
std::string StartFromRestWarning(const StartFromRest& start, double tension_min);

}  // namespace cdpm
