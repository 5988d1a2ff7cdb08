#pragma once
// The min-vibration goal's measure (docs/synthesis.md, "The min-vibration goal"; docs/model.md
// §5, §11): the energy of a performance output z in response to a set of disturbance directions,
// an H2 norm of the closed loop ṡ = A s (closed_loop.h) started at s(0) = x₀ᵢ,
//   J = Σᵢ ωᵢ ∫₀^∞ ‖z(t)‖² dt = tr(X₀ᵀ P X₀),   Aᵀ P + P A + C_zᵀ C_z = 0,
// X₀ = [√ωᵢ x₀ᵢ]. The performance output, in physical units:
//   z = [Δx_EE (3) [m];  w_u · u [m/s or m];  w_L · ΔL [m]]   (w_u, w_L the weights below),
//   a rigid platform's (LinearModel::ee_num_dofs = 6): Δx_EE = [Δp_G (3) [m]; w_θ Δθ (3) [m]],
//   the centre of mass's displacement and the small world-frame rotation (model.md §9),
//   rate (τ = 0 or τ > 0): u = the commanded winch rate −K_T ΔT − K_L ΔL [m/s] (the lag's input),
//                          ΔL the winch offsets, a part of the state;
//   length:                u = ΔL = −(I + K_T D)⁻¹ K_T C Δx [m] (the command is the offset, so
//                          the two rows coincide: z carries (w_u² + w_L²)^½ ΔL).
// The disturbance directions x₀ᵢ (state coordinates of closed_loop.h, winch parts zero):
//   impulse_x, _y, _z: a unit force impulse [1 N·s] on the EE along the axis: Δx = 0,
//                      Δẋ = M⁻¹ e_EE,axis (the consistent or lumped mass as the model has it);
//   moment_x, _y, _z:  a rigid platform only: a unit moment impulse [1 N·m·s] about the world
//                      axis through the centre of mass, Δẋ = M⁻¹ e_θ,axis;
//   start:             the quasi-static velocity field of the trajectory at the sample,
//                      Δẋ = K⁻¹ B L̇_nom (L̇_nom: N nominal length rates [m/s]), Δx = 0: the
//                      velocity error an abrupt start (or stop) of the nominal lengths leaves,
//                      the winch parts zero since L_nom(t) is commanded feed-forward;
//                      with w_T > 0 its z is [z; w_T ΔT] (ΔT = C Δx + D ΔL, the EE-end tensions).
#include <Eigen/Core>

#include "cdpm/design/actuator_model.h"
#include "cdpm/design/gains.h"
#include "cdpm/design/linear_model.h"

namespace cdpm {

struct VibrationWeights {
  double rate = 0.3;     // w_u [s]: weight of the command u (rate) in z; for length, of ΔL [-]
  double offset = 1.0;   // w_L [-]: weight of the winch offsets ΔL in z
  // w_T [m/N] (rate only): the start direction's z also carries w_T·ΔT, its EE-end tension
  // variations, so that the winches follow the start's payout fast enough for the trailing
  // cables to stay taut (docs/synthesis.md, "Slack at the start"). 0: none.
  double tension = 0.0;
  // ωᵢ of the impulse directions along x, y, z [1/(N·s)²] and of the start direction [-];
  // 0 drops a direction (the start direction is dropped when L̇_nom is absent or zero).
  double impulse_x = 1.0, impulse_y = 1.0, impulse_z = 1.0;
  double start = 1.0;
  // A rigid platform only (ignored for a point mass, whose figures do not change):
  // w_θ [m/rad], the weight of the rotation in z, 1: a 1 mrad rotation counts as a 1 mm
  // displacement (the units of the simulation's EE errors, model.md §9); and ωᵢ of the moment
  // impulses about x, y, z [1/(N·m·s)²].
  double rotation = 1.0;
  double moment_x = 1.0, moment_y = 1.0, moment_z = 1.0;

  // Throws InputError "synthesis.vibration.<field> = <value>: <rule>" for a negative or
  // non-finite weight, or when every direction weight is 0.
  void Validate() const;
};

// X₀ (ClosedLoopStateCount × m): the weighted directions with ωᵢ > 0, in the order impulse x,
// y, z, (a platform's moment x, y, z), start. length_rate: L̇_nom (N) or empty (no start direction).
// Throws InputError if length_rate has a size other than 0 or N or is not finite.
Eigen::MatrixXd DisturbanceDirections(const LinearModel& model, const ActuatorModel& actuator,
                                      const VibrationWeights& weights,
                                      const Eigen::VectorXd& length_rate);

// C_z (e + 2N rows, rate; e + N, length; e = 3 for a point mass, 6 for a platform) ×
// ClosedLoopStateCount, for the gains (physical units).
Eigen::MatrixXd PerformanceOutput(const LinearModel& model, const ActuatorModel& actuator,
                                  const Gains& gains, const VibrationWeights& weights);

// J at the gains on the full physical model, with the start's tension term when w_T > 0 (dense Lyapunov solve, lyapunov.h); +inf when the
// closed loop is not strictly stable. Units: m²·s per (N·s)² for the impulses, m²·s for the start.
double VibrationEnergy(const LinearModel& model, const ActuatorModel& actuator, const Gains& gains,
                       const VibrationWeights& weights, const Eigen::VectorXd& length_rate);

}  // namespace cdpm
