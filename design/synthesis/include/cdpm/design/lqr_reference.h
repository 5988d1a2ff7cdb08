#pragma once
// The full-state LQR reference of the vibration goal (docs/model.md §11, docs/limits-command.md):
// the winch command u (rate: ΔL̇, length: ΔL) that minimises the energy of the EE displacement
// and of the winch offsets,
//   J = ∫ (‖Δx_EE‖²/x_ref² + ‖ΔL‖²/L_ref² + ‖u‖²/u_ref²) dt,
// on the linearised plant in the state of closed_loop.h, and its cost for unit force impulses on
// the EE: the bound a static output feedback of the same winches is compared against.
#include <array>

#include <Eigen/Core>

#include "cdpm/design/actuator_model.h"
#include "cdpm/design/linear_model.h"
#include "cdpm/design/lqr.h"

namespace cdpm {

struct VibrationLqrOptions {
  double ee_displacement_ref = 1e-3;  // x_ref [m]: an EE displacement of this much costs 1
  double winch_offset_ref = 1e-2;     // L_ref [m] (rate only; without it the winches drift)
  double command_ref = 0.1;           // u_ref [m/s] for rate, [m] for length

  void Validate() const;  // throws InputError naming the field
};

struct VibrationLqrReference {
  LqrSolution lqr;                 // P, K (u = −K s), status
  Eigen::MatrixXd state_weight;    // Q, state size²
  Eigen::MatrixXd command_weight;  // R, N × N
  // Initial states of a unit force impulse [N·s] on the EE along x, y, z (Δẋ = M⁻¹ e_axis), columns.
  Eigen::MatrixXd impulse_states;
  std::array<double, 3> impulse_cost{};  // s₀ᵀ P s₀ per axis [-]
  double h2_cost = 0.0;                  // tr(X₀ᵀ P X₀) = Σ of the three [-]
};

// The plant (closed_loop.h's state; rate: s = [Δx; Δẋ; ΔL], u = ΔL̇; length: s = [Δx; Δẋ],
// u = ΔL; rate with lag adds ν and u is the commanded rate). The model must be strictly damped
// (e.g. the design's assumed β) or every undamped mode controllable, else lqr.status says there
// is no stabilising solution. Cost: one LQR of the plant's size.
VibrationLqrReference ComputeVibrationLqr(const LinearModel& model, const ActuatorModel& actuator,
                                          const VibrationLqrOptions& options = {});

// The open-loop plant matrices of that state: ṡ = A s + B u.
void OpenLoopPlant(const LinearModel& model, const ActuatorModel& actuator, Eigen::MatrixXd* A,
                   Eigen::MatrixXd* B);

}  // namespace cdpm
