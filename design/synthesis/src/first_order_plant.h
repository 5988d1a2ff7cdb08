#pragma once
// The open-loop plant in first-order form, the common ground of the physical closed-loop matrix
// (closed_loop.h) and of the optimiser's reduced modal realisation:
//   ẋ_p = A x_p + B ℓ,   ΔT = C x_p + D ℓ,   Δx = P x_p,
// with ℓ = ΔL / length_unit the (possibly scaled) winch length variation.
#include <Eigen/Core>

#include "cdpm/design/actuator_model.h"
#include "cdpm/design/linear_model.h"

namespace cdpm::detail {

struct FirstOrderPlant {
  Eigen::MatrixXd A;             // n_p × n_p
  Eigen::MatrixXd B;             // n_p × N
  Eigen::MatrixXd C;             // N × n_p [N per unit of x_p]
  Eigen::MatrixXd D;             // N × N [N per unit of ℓ] (diagonal unless statically corrected)
  Eigen::MatrixXd displacement;  // P: ndof × n_p, maps the plant state to the physical Δx [m]
  double length_unit = 1.0;      // ΔL = length_unit · ℓ [m]

  int num_states() const { return static_cast<int>(A.rows()); }
  int num_cables() const { return static_cast<int>(B.cols()); }
};

// x_p = [Δx; Δẋ], ℓ = ΔL [m]: the model as it is (model.md §4).
FirstOrderPlant PhysicalPlant(const LinearModel& model);

// Which undamped modes a modal plant keeps.
struct ModalSelection {
  double cutoff_hz = 0.0;     // modes at or above it enter quasi-statically (<= 0: none)
  double coupling_min = 0.0;  // below the cutoff, drop modes with coupling below it (0: none)
  double participation_keep = 0.05;  // ... unless their open-loop EE participation is >= this
};

// x_p = [Ω q; q̇] over the kept mass-normalised undamped modes Φ (K Φ = M Φ Ω², Δx = Φ q),
// with ℓ = ΔL / length_unit. Modes at or above the cutoff enter quasi-statically:
// D += C Φ_h Ω_h⁻² Φ_hᵀ B (static correction). A mode below the cutoff is not kept as a state
// when its coupling ‖C φ‖ ‖φᵀ B‖ / (ω² mean|D_ii|) (its share of the static tension response)
// is below coupling_min and its EE participation is below participation_keep; it enters
// quasi-statically too (its static compliance matters to the slow real modes of the leak). Keeping every mode is a
// similarity transform of PhysicalPlant (same closed-loop spectrum).
// Cost: one generalised symmetric eigen-decomposition of (K, M), O(ndof³).
FirstOrderPlant ModalPlant(const LinearModel& model, const ModalSelection& selection,
                           double length_unit);

// The closed-loop matrix for the plant and gains expressed in the plant's ℓ units
// (K_T: N × N per newton, K_L: N [1/s]); state layout as in closed_loop.h with ΔL replaced by ℓ.
// Returns false (and leaves *a_cl unspecified) if, for length, I + K_T D is singular.
bool AssembleClosedLoop(const FirstOrderPlant& plant, const ActuatorModel& actuator,
                        const Eigen::MatrixXd& K_T, const Eigen::VectorXd& K_L,
                        Eigen::MatrixXd* a_cl);

// Row offset, in the closed-loop state, of the command rows that K_T and K_L multiply
// (rate: the ℓ rows; rate with lag: the ν rows), and the factor they are multiplied by (1 or 1/τ).
struct CommandRows {
  int first_row = 0;
  int length_state = 0;  // offset of ℓ in the state (rate), −1 for length
  double factor = 1.0;
};
CommandRows CommandRowsOf(const FirstOrderPlant& plant, const ActuatorModel& actuator);

}  // namespace cdpm::detail
