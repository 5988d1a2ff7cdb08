#pragma once
// The run from rest onto a trajectory that starts moving, on the linear closed loop
// (docs/synthesis.md, "Slack at the start"): the EE at rest while the nominal lengths start at
// L̇_nom is the state error Δx = 0, Δẋ = −ẋ* (vibration_energy.h, the start direction), the
// winch offsets zero. Its EE-end tensions T_ref + ΔT(t), ΔT = C Δx + D ΔL, on the exact
// discretisation e^{A h} of the closed loop (closed_loop.h), tell whether a cable the
// feed-forward pays out goes slack before the EE follows: a linear tension below 0 N.
#include <Eigen/Core>

#include "cdpm/design/actuator_model.h"
#include "cdpm/design/gains.h"
#include "cdpm/design/linear_model.h"

namespace cdpm {

struct StartTransientTensions {
  Eigen::VectorXd min_tension;  // per cable: min over t ∈ [0, horizon] of T_ref,i + ΔT_i(t) [N]
  Eigen::VectorXd at;           // the time of that minimum [s]
};

// The rate actuator only (with or without a winch lag: ΔL is a part of its state). gains with a
// zero K_T and K_L give the run without control. horizon [s] > 0, step h [s] in (0, horizon].
// Throws InputError for the length actuator, sizes that do not match the model, or a bad horizon.
StartTransientTensions PredictStartTransientTensions(const LinearModel& model, const ActuatorModel& actuator,
                                                     const Gains& gains, const Eigen::VectorXd& length_rate,
                                                     const Eigen::VectorXd& tension_ref,
                                                     double horizon = 0.2, double step = 5e-4);

}  // namespace cdpm
