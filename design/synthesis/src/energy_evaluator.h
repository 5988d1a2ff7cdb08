#pragma once
// The min-vibration goal's cost and its exact gradient on one plant realisation
// (first_order_plant.h), in the plant's gain units (docs/synthesis.md, "The min-vibration goal"):
//   J(K) = tr(X₀ᵀ P X₀),   Aᵀ P + P A + C_zᵀ C_z = 0   (vibration_energy.h),
// and, by the adjoint (Levine–Athans) equation A S + S Aᵀ + X₀ X₀ᵀ = 0,
//   dJ = 2 ⟨P S, dA⟩ + ⟨S, d(C_zᵀ C_z)⟩,
// where only the command rows of A (rate) and the command row of C_z depend on K:
//   rate:   A[cmd, :] = c F, z_u = w_u·unit·F s, F = −(K_T [C, D, 0] + K_L E_ℓ) (N × n_s),
//           dJ/dF = 2c (P S)[cmd, :] + 2 (w_u unit)² F S,
//           dJ/dK_T = −(dJ/dF) [C, D, 0]ᵀ,   dJ/dK_L,i = −(dJ/dF)(i, ℓ_i);
//   length: A = A_p − B H C, H = (I + K_T D)⁻¹ K_T, z_u,L = −unit·w H C x_p,
//           dJ/dH = −2 Bᵀ P S Cᵀ + 2 W H C S Cᵀ (W = (w_u² + w_L²) unit²),
//           dJ/dK_T = (I + K_T D)⁻ᵀ (dJ/dH) (I + D K_T)⁻ᵀ.
// With w_T > 0 (rate) the start direction x_s also weighs its EE-end tensions ΔT = C_T s:
//   J += x_sᵀ P_T x_s,  Aᵀ P_T + P_T A + C_Tᵀ C_T = 0,  dJ += 2 ⟨P_T S_s, dA⟩ (C_T: no K in it).
// Cost per evaluation: one complex Schur form of A (n_s × n_s) and two Lyapunov solves
// (lyapunov.h), four with the start's tension term, O(n_s³).
#include <Eigen/Core>

#include "cdpm/design/actuator_model.h"
#include "cdpm/design/linear_model.h"
#include "cdpm/design/vibration_energy.h"
#include "first_order_plant.h"

namespace cdpm::detail {

class EnergyEvaluator final {
 public:
  // The plant's state must be x_p = [p; v] with Δx = P₁ p and Δẋ = P₁ A₁₂ v (both realisations
  // of first_order_plant.h). The disturbance velocities w are projected on the plant's modes in
  // the mass metric: v = (ΦᵀMΦ)⁻¹ Φᵀ M w, Φ = P₁ A₁₂ (exact for the physical plant, the modal
  // coordinates q̇ = Φᵀ M w for a modal one). Throws InputError as DisturbanceDirections does.
  EnergyEvaluator(const LinearModel& model, const FirstOrderPlant& plant,
                  const ActuatorModel& actuator, const VibrationWeights& weights,
                  const Eigen::VectorXd& length_rate);

  // J at K_T (N × m: the stacked gain on the plant's measurements), K_L (N) in the plant's units; with dK_T, dK_L non-null also dJ/dK_T and
  // dJ/dK_L. Returns false if A is not strictly stable or the Lyapunov equations are singular.
  bool Evaluate(const Eigen::MatrixXd& K_T, const Eigen::VectorXd& K_L, double* j,
                Eigen::MatrixXd* dK_T, Eigen::VectorXd* dK_L);

  const Eigen::MatrixXd& directions() const { return x0_; }  // X₀, n_s × m
  // C_z at K_T, K_L (plant units), (e + 2N or e + N) × n_s, e = 3 (point mass) or 6 (platform).
  Eigen::MatrixXd PerformanceOutput(const Eigen::MatrixXd& K_T, const Eigen::VectorXd& K_L) const;

 private:
  FirstOrderPlant plant_;
  ActuatorModel actuator_;
  VibrationWeights weights_;
  CommandRows rows_;
  int num_states_ = 0;
  Eigen::MatrixXd x0_;       // n_s × m
  Eigen::MatrixXd ee_;       // e × n_p: Δx_EE of the plant state (a platform's: [Δp; w_θ Δθ])
  Eigen::MatrixXd tension_;  // m × n_s: y = [C, D, 0] s (rate); m × n_p, C (length)
  Eigen::MatrixXd a_cl_;
  int start_column_ = -1;            // the start direction's column of x0_, −1: none
  Eigen::MatrixXd start_tension_q_;  // C_Tᵀ C_T, C_T = w_T [ΔT rows of tension_]; empty: none
};

}  // namespace cdpm::detail
