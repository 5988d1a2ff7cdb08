#pragma once
// The measurable outputs of the linearised robot (docs/model.md §4, §11, and the sensor sets of
// docs/limits-command.md): every sensor is a row of
//   y = C_x Δx + C_v Δẋ + C_L ΔL
// about an equilibrium (x*, L*), with Δx the ndof free coordinates [m] and ΔL the N winch offsets [m].
#include <string>
#include <vector>

#include <Eigen/Core>

#include "cdpm/design/fe_model.h"
#include "cdpm/design/static_equilibrium.h"

namespace cdpm {

// Which sensors a set holds. The winch offsets (encoders) are always measured: the leak needs them.
struct SensorSet {
  bool ee_tension = true;       // load cells at the EE: tension of every cable's last element [N]
  bool anchor_tension = false;  // load cells at the winch: tension of every cable's first element [N]
  bool ee_velocity = false;     // an IMU or tracker on the EE: the EE velocity, x y z [m/s]

  // "ee-tension+winch", "ee-tension+anchor-tension+winch", ... (the blocks in output order).
  std::string Name() const;
  // The measured blocks besides the winch offsets, comma-separated in output order: "ee-tension",
  // "ee-tension,anchor-tension,ee-velocity" (the `--sensors` flag and the schedule's "sensors").
  std::string ListName() const;
  bool operator==(const SensorSet& o) const {
    return ee_tension == o.ee_tension && anchor_tension == o.anchor_tension &&
           ee_velocity == o.ee_velocity;
  }
  bool operator!=(const SensorSet& o) const { return !(*this == o); }
};

// The inverse of ListName: a comma-separated list of "ee-tension", "anchor-tension",
// "ee-velocity" in any order, each at most once, ee-tension included (every set of the
// synthesis measures the EE-end tensions). Throws InputError naming `where` and the entry.
SensorSet SensorSetFromList(const std::string& list, const std::string& where = "sensors");

// The output rows of a sensor set, blocks in this order: EE-end tensions (N rows, when measured),
// anchor-end tensions (N), winch offsets (N, always), EE velocity (3).
struct SensorOutputs {
  Eigen::MatrixXd position;  // C_x: rows × ndof [N/m] for tensions, 0 for offsets and velocity
  Eigen::MatrixXd velocity;  // C_v: rows × ndof, the identity on the EE's x y z dofs [-]
  Eigen::MatrixXd length;    // C_L: rows × N; ∂T/∂L for tensions [N/m] (diagonal), I for offsets
  std::vector<std::string> names;  // one per row: "T_ee[0]", "T_anchor[2]", "dL[1]", "v_ee.z"

  int num_outputs() const { return static_cast<int>(position.rows()); }
  // [C_x, C_v, C_L]: the output matrix on the rate actuator's state s = [Δx; Δẋ; ΔL]
  // (closed_loop.h), rows × (2 ndof + N).
  Eigen::MatrixXd RateStateMatrix() const;
};

// Tension rows from the element law of model.md §2: for the element (a, b) of cable i,
// T = EA (Lc − l)/l, ∂T/∂x_b = (EA/l) eᵀ = −∂T/∂x_a (an anchor node is fixed and has no column),
// ∂T/∂L_i = (∂T/∂l)/n = −EA Lc/(l² n). The EE-end rows equal Linearize's C and D. A slack element
// has zero rows. `equilibrium` gives x* and L*; nothing else of it is read.
SensorOutputs ComputeSensorOutputs(const FeModel& model, const Equilibrium& equilibrium,
                                   const SensorSet& sensors);

}  // namespace cdpm
