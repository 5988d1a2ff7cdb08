#pragma once
// The open-loop plant in first-order form, the common ground of the physical closed-loop matrix
// (closed_loop.h) and of the optimiser's reduced modal realisation:
//   ẋ_p = A x_p + B ℓ,   y = C x_p + D ℓ,   Δx = P x_p,
// with ℓ = ΔL / length_unit the (possibly scaled) winch length variation and y the stacked
// measurements of the sensor set (gains.h): [ΔT (N); ΔT_a (N, when measured); Δv / length_unit (3,
// when measured)]. The EE velocity rows are scaled by 1/length_unit so that its gain block is the
// same number in the plant's units as in physical ones (K̂ = K · length_unit⁻¹ for tensions, K̂_V = K_V).
#include <Eigen/Core>

#include "cdpm/design/actuator_model.h"
#include "cdpm/design/linear_model.h"
#include "cdpm/design/gains.h"
#include "cdpm/design/sensor_outputs.h"

namespace cdpm::detail {

struct FirstOrderPlant {
  Eigen::MatrixXd A;             // n_p × n_p
  Eigen::MatrixXd B;             // n_p × N
  Eigen::MatrixXd C;             // m × n_p [N per unit of x_p] (tension rows)
  Eigen::MatrixXd D;             // m × N [N per unit of ℓ] (diagonal blocks unless statically
                                 // corrected; zero for the velocity rows)
  Eigen::MatrixXd displacement;  // P: ndof × n_p, maps the plant state to the physical Δx [m]
  double length_unit = 1.0;      // ΔL = length_unit · ℓ [m]

  int num_states() const { return static_cast<int>(A.rows()); }
  int num_cables() const { return static_cast<int>(B.cols()); }
};

// The measured rows of a sensor set in physical coordinates, y = C_x Δx + C_v Δẋ + D_L ΔL
// (sensor_outputs.h without the winch offsets), from the LinearModel's EE-end and anchor-end
// tension rows and its ee_dof. Throws InputError if the set measures anchor tensions and the
// model has none.
struct MeasuredRows {
  Eigen::MatrixXd position;  // C_x: m × ndof
  Eigen::MatrixXd velocity;  // C_v: m × ndof
  Eigen::MatrixXd length;    // D_L: m × N
};
MeasuredRows MeasuredRowsOf(const LinearModel& model, const SensorSet& sensors);

// x_p = [Δx; Δẋ], ℓ = ΔL [m]: the model as it is (model.md §4).
FirstOrderPlant PhysicalPlant(const LinearModel& model, const SensorSet& sensors = {});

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
// The tension rows of every sensor enter the coupling and the static correction; the velocity
// rows see the kept modes only (a quasi-static mode's velocity follows ℓ̇, neglected).
FirstOrderPlant ModalPlant(const LinearModel& model, const ModalSelection& selection,
                           double length_unit, const SensorSet& sensors = {});

// The closed-loop matrix for the plant and gains expressed in the plant's ℓ units
// (K_T: the stacked N × m gain on y, K_L: N [1/s]); state layout as in closed_loop.h with ΔL
// replaced by ℓ.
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
