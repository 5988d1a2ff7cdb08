#pragma once
// The closed loop of the linearised FE model with the vibration controller
// (docs/model.md §4–6): the state matrix for each actuator model and its spectrum.
#include <complex>
#include <vector>

#include <Eigen/Core>

#include "cdpm/design/actuator_model.h"
#include "cdpm/design/gains.h"
#include "cdpm/design/linear_model.h"

namespace cdpm {

// The closed-loop state matrix A_cl (ṡ = A_cl s), in physical coordinates:
//   length:        s = [Δx; Δẋ],           ΔL = −(I + K D)⁻¹ K C s;
//   rate,   τ = 0: s = [Δx; Δẋ; ΔL],       ΔL̇ = −K y − K_L ΔL;
//   rate,   τ > 0: s = [Δx; Δẋ; ΔL; ν],    ΔL̇ = ν, τ ν̇ + ν = −K y − K_L ΔL;
// with M Δẍ + C_d Δẋ + K Δx = B ΔL and the measurements of the gains' sensor set (gains.h)
// y = [ΔT; ΔT_a; Δv] = C s + D ΔL, K = gains.Stacked() (= K_T for the EE-end tensions alone:
// ΔT = C Δx + D ΔL). Size ClosedLoopStateCount(...).
// Throws InputError if the gains' sizes do not match the model, the model lacks the anchor rows
// the gains need, or, for length, I + K D is singular.
Eigen::MatrixXd ClosedLoopMatrix(const LinearModel& model, const ActuatorModel& actuator,
                                 const Gains& gains);

// One closed-loop eigenvalue; conjugate pairs are listed once (Im λ >= 0).
struct ClosedLoopMode {
  std::complex<double> eigenvalue;  // λ [1/s]
  double damping = 0.0;             // ζ = −Re λ / |λ| (a real negative λ has ζ = 1)
  double decay = 0.0;               // σ = −Re λ [1/s]
  double frequency_hz = 0.0;        // |Im λ| / 2π [Hz]
  double ee_participation = 0.0;    // π of the displacement part of the eigenvector, in [0, 1]
  bool is_ee_mode = false;          // π >= participation_min
};

struct ClosedLoopFigures {
  double min_ee_damping = 0.0;     // min ζ over the EE modes (1 if there are none)
  double min_ee_decay = 0.0;       // min σ over the EE modes [1/s] (+inf if there are none)
  double spectral_abscissa = 0.0;  // max Re λ over ALL closed-loop eigenvalues [1/s]
  int num_ee_modes = 0;            // EE modes counted once per conjugate pair
  bool stable = false;             // every eigenvalue has Re λ < 0 (strict, no tolerance)
  std::vector<ClosedLoopMode> modes;  // every eigenvalue (pairs once), ascending |λ|
};

// Recomputes everything from scratch, independently of any optimiser: builds ClosedLoopMatrix,
// eigen-decomposes it (Eigen::EigenSolver, dense), takes the EE participation of each
// eigenvector's displacement part (ee_participation.h), then ζ, σ and the figures above.
// A mode that does not move the structure (‖Δx‖ <= 1e-9 ‖ΔL‖, e.g. the prestress mode with
// ΔL ∈ ker B) has π = 0. Cost: one dense eigen-decomposition with eigenvectors, O(n³)
// (≈ 10 ms for the paper case's 106 states).
ClosedLoopFigures AnalyzeClosedLoop(const LinearModel& model, const ActuatorModel& actuator,
                                    const Gains& gains, double participation_min = 0.2);

}  // namespace cdpm
