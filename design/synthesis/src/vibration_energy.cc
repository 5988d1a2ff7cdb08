// VibrationWeights and the min-vibration measure on the full physical model (vibration_energy.h).
#include "cdpm/design/vibration_energy.h"

#include <cmath>
#include <limits>
#include <sstream>

#include "cdpm/runtime/input_error.h"
#include "energy_evaluator.h"
#include "first_order_plant.h"

namespace cdpm {
namespace {

void RequireWeight(double value, const char* field) {
  if (std::isfinite(value) && value >= 0.0) return;
  std::ostringstream out;
  out << "synthesis.vibration." << field << " = " << value << ": must be finite and >= 0";
  throw InputError(out.str());
}

}  // namespace

void VibrationWeights::Validate() const {
  RequireWeight(rate, "rate");
  RequireWeight(offset, "offset");
  RequireWeight(tension, "tension");
  RequireWeight(impulse_x, "impulse_x");
  RequireWeight(impulse_y, "impulse_y");
  RequireWeight(impulse_z, "impulse_z");
  RequireWeight(start, "start");
  RequireWeight(rotation, "rotation");
  RequireWeight(moment_x, "moment_x");
  RequireWeight(moment_y, "moment_y");
  RequireWeight(moment_z, "moment_z");
  if (impulse_x + impulse_y + impulse_z + start <= 0.0) {
    throw InputError("synthesis.vibration.start = 0: at least one direction weight must be > 0");
  }
}

Eigen::MatrixXd DisturbanceDirections(const LinearModel& model, const ActuatorModel& actuator,
                                      const VibrationWeights& weights,
                                      const Eigen::VectorXd& length_rate) {
  return detail::EnergyEvaluator(model, detail::PhysicalPlant(model), actuator, weights,
                                 length_rate)
      .directions();
}

Eigen::MatrixXd PerformanceOutput(const LinearModel& model, const ActuatorModel& actuator,
                                  const Gains& gains, const VibrationWeights& weights) {
  gains.Validate(model.num_cables(), "gains", model.ee_num_dofs);
  return detail::EnergyEvaluator(model, detail::PhysicalPlant(model, gains.sensors()), actuator,
                                 weights, {})
      .PerformanceOutput(gains.Stacked(), gains.K_L);
}

double VibrationEnergy(const LinearModel& model, const ActuatorModel& actuator, const Gains& gains,
                       const VibrationWeights& weights, const Eigen::VectorXd& length_rate) {
  gains.Validate(model.num_cables(), "gains", model.ee_num_dofs);
  detail::EnergyEvaluator evaluator(model, detail::PhysicalPlant(model, gains.sensors()), actuator,
                                    weights, length_rate);
  double j = 0.0;
  if (!evaluator.Evaluate(gains.Stacked(), gains.K_L, &j, nullptr, nullptr)) {
    return std::numeric_limits<double>::infinity();
  }
  return j;
}

}  // namespace cdpm
