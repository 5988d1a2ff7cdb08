#include "cdpm/design/lqr_reference.h"

#include <cmath>
#include <sstream>

#include <Eigen/Cholesky>

#include "cdpm/runtime/input_error.h"
#include "first_order_plant.h"

namespace cdpm {

void VibrationLqrOptions::Validate() const {
  auto check = [](const char* field, double value) {
    if (!(value > 0.0) || !std::isfinite(value)) {
      std::ostringstream out;
      out << "vibration_lqr." << field << " = " << value << ": must be a finite number > 0";
      throw InputError(out.str());
    }
  };
  check("ee_displacement_ref", ee_displacement_ref);
  check("winch_offset_ref", winch_offset_ref);
  check("command_ref", command_ref);
}

void OpenLoopPlant(const LinearModel& model, const ActuatorModel& actuator, Eigen::MatrixXd* A,
                   Eigen::MatrixXd* B) {
  actuator.Validate();
  const detail::FirstOrderPlant plant = detail::PhysicalPlant(model);
  const int np = plant.num_states(), N = plant.num_cables();
  if (actuator.kind == ActuatorKind::kLength) {
    *A = plant.A;
    *B = plant.B;
    return;
  }
  const bool lag = actuator.winch_lag > 0.0;
  const int ns = np + (lag ? 2 : 1) * N;
  A->setZero(ns, ns);
  B->setZero(ns, N);
  A->topLeftCorner(np, np) = plant.A;
  A->block(0, np, np, N) = plant.B;
  if (lag) {  // ℓ̇ = ν, τ ν̇ = −ν + u
    A->block(np, np + N, N, N).setIdentity();
    A->block(np + N, np + N, N, N).diagonal().setConstant(-1.0 / actuator.winch_lag);
    B->block(np + N, 0, N, N).diagonal().setConstant(1.0 / actuator.winch_lag);
  } else {
    B->block(np, 0, N, N).setIdentity();
  }
}

VibrationLqrReference ComputeVibrationLqr(const LinearModel& model, const ActuatorModel& actuator,
                                          const VibrationLqrOptions& options) {
  options.Validate();
  Eigen::MatrixXd A, B;
  OpenLoopPlant(model, actuator, &A, &B);
  const int n = model.num_dofs(), N = model.num_cables(), ns = static_cast<int>(A.rows());
  VibrationLqrReference ref;
  ref.state_weight = Eigen::MatrixXd::Zero(ns, ns);
  ref.state_weight.block<3, 3>(model.ee_dof, model.ee_dof).diagonal().setConstant(
      1.0 / (options.ee_displacement_ref * options.ee_displacement_ref));
  if (actuator.kind == ActuatorKind::kRate) {
    ref.state_weight.block(2 * n, 2 * n, N, N).diagonal().setConstant(
        1.0 / (options.winch_offset_ref * options.winch_offset_ref));
  }
  ref.command_weight = Eigen::MatrixXd::Identity(N, N) / (options.command_ref * options.command_ref);
  ref.lqr = SolveLqr(A, B, ref.state_weight, ref.command_weight);
  ref.impulse_states = Eigen::MatrixXd::Zero(ns, 3);
  const Eigen::LLT<Eigen::MatrixXd> mass(model.mass);
  for (int a = 0; a < 3; ++a) {
    Eigen::VectorXd f = Eigen::VectorXd::Zero(n);
    f(model.ee_dof + a) = 1.0;
    ref.impulse_states.col(a).segment(n, n) = mass.solve(f);
  }
  if (ref.lqr.solved()) {
    for (int a = 0; a < 3; ++a) {
      ref.impulse_cost[a] = ref.impulse_states.col(a).dot(ref.lqr.P * ref.impulse_states.col(a));
      ref.h2_cost += ref.impulse_cost[a];
    }
  } else {
    ref.impulse_cost = {NAN, NAN, NAN};
    ref.h2_cost = NAN;
  }
  return ref;
}

}  // namespace cdpm
