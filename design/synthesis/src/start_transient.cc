#include "cdpm/design/start_transient.h"

#include <cmath>
#include <string>

#include <unsupported/Eigen/MatrixFunctions>

#include "cdpm/design/closed_loop.h"
#include "cdpm/design/vibration_energy.h"
#include "cdpm/runtime/input_error.h"

namespace cdpm {

StartTransientTensions PredictStartTransientTensions(const LinearModel& model, const ActuatorModel& actuator,
                                                     const Gains& gains, const Eigen::VectorXd& length_rate,
                                                     const Eigen::VectorXd& tension_ref, double horizon,
                                                     double step) {
  const int n = model.num_dofs(), N = model.num_cables();
  if (actuator.kind != ActuatorKind::kRate) {
    throw InputError("start transient: needs the rate actuator (with length, ΔT depends on the gains' sensors)");
  }
  if (tension_ref.size() != N) {
    throw InputError("start transient: tension_ref has " + std::to_string(tension_ref.size()) +
                     " entries, expected " + std::to_string(N));
  }
  if (!(horizon > 0 && std::isfinite(horizon) && step > 0 && step <= horizon)) {
    throw InputError("start transient: expected 0 < step <= horizon, got step " + std::to_string(step) +
                     " s, horizon " + std::to_string(horizon) + " s");
  }
  VibrationWeights start_only;
  start_only.impulse_x = start_only.impulse_y = start_only.impulse_z = 0.0;
  const Eigen::MatrixXd directions = DisturbanceDirections(model, actuator, start_only, length_rate);
  StartTransientTensions out{tension_ref, Eigen::VectorXd::Zero(N)};
  if (directions.cols() == 0) return out;  // L̇_nom = 0: the trajectory starts at rest
  // The start direction is +ẋ* (the velocity the EE should have); the run from rest is its negative.
  Eigen::VectorXd s = -directions.col(0);
  const Eigen::MatrixXd phi = (ClosedLoopMatrix(model, actuator, gains) * step).exp();
  const int steps = static_cast<int>(std::ceil(horizon / step - 1e-9));
  for (int k = 0; k <= steps; ++k) {
    const Eigen::VectorXd dT = model.output * s.head(n) + model.feedthrough.cwiseProduct(s.segment(2 * n, N));
    for (int i = 0; i < N; ++i) {
      if (tension_ref[i] + dT[i] < out.min_tension[i]) out.min_tension[i] = tension_ref[i] + dT[i], out.at[i] = k * step;
    }
    s = phi * s;
  }
  return out;
}

}  // namespace cdpm
