#pragma once
// Static output-feedback gains of the vibration controller (docs/model.md §5):
//   rate:   ΔL̇ (commanded) = −K_T ΔT − K_A ΔT_a − K_V Δv − K_L ΔL,
//   length: ΔL (commanded) = −K_T ΔT − K_A ΔT_a − K_V Δv,
// ΔT = EE-end tension variations [N], ΔL = winch length variations [m], and, for the sensor sets
// that measure them (sensor_outputs.h), ΔT_a = anchor-end tension variations [N] and
// Δv = EE velocity variation about the nominal EE velocity [m/s] (docs/synthesis.md, "Sensor sets").
// Sign: D_ii = ∂T_i/∂L_i < 0, so the tension feedback that damps (pay cable out when its tension
// rises, ΔL̇_i = +g ΔT_i, g > 0, integral force feedback) is K_T = −g·I: damping gains have a
// NEGATIVE diagonal in this convention.
#include <Eigen/Core>

#include "cdpm/design/sensor_outputs.h"

namespace cdpm {

struct Gains {
  // N × N. Row i: cable i's command per newton of each cable's tension variation;
  // [m/(s·N)] for rate, [m/N] for length.
  Eigen::MatrixXd K_T;
  // N, the diagonal of the leak gain [1/s] (rate only, > 0 in a design); zeros for length.
  Eigen::VectorXd K_L;
  // N × N, per newton of each cable's anchor-end tension variation (units as K_T); empty (0 × 0)
  // when the sensor set has no anchor-end load cells.
  Eigen::MatrixXd K_A{};
  // N × 3, per m/s of the EE velocity variation x y z; [m/m] = [-] for rate, [s] for length;
  // a rigid platform's N × 6 on its twist [v_G; ω] (model.md §9: the centre of mass's velocity
  // [m/s], then the angular velocity in the world frame [rad/s]; the last 3 columns in [m/rad] for
  // rate, [m s/rad] for length); empty (0 × 0) when the sensor set has no EE velocity.
  Eigen::MatrixXd K_V{};

  int num_cables() const { return static_cast<int>(K_T.rows()); }
  // The sensor set these gains feed back: EE-end tensions, plus anchor tensions when K_A is not
  // empty, plus the EE velocity when K_V is not empty (winch offsets always).
  SensorSet sensors() const { return SensorSet{true, K_A.size() > 0, K_V.size() > 0}; }
  // [K_T, K_A, K_V]: N × m on the stacked measurements [ΔT; ΔT_a; Δv] of sensors().
  Eigen::MatrixXd Stacked() const;
  // Throws InputError naming `where` if the sizes do not match N or an entry is not finite;
  // velocity_rows (3 or 6: the model's EE dofs) fixes K_V's width, 0 accepts either.
  void Validate(int num_cables, const char* where = "gains", int velocity_rows = 0) const;
};

// The number of stacked measurements m of a sensor set (winch offsets excluded): N per tension
// block, velocity_rows for the EE velocity: 3 for a point mass, 6 for a platform's twist
// (LinearModel::ee_num_dofs). Throws InputError if ee_tension is false (every set measures the
// EE-end tensions).
int NumMeasurements(const SensorSet& sensors, int num_cables, int velocity_rows = 3);
// Splits a stacked N × m gain (Gains::Stacked) into *gains' K_T, K_A, K_V for `sensors` (K_V:
// the 3 or 6 columns left after the tension blocks).
void UnstackGains(const SensorSet& sensors, const Eigen::MatrixXd& stacked, Gains* gains);

enum class GainStructure { kFull, kDiagonal };  // structure of K_T (K_L is always diagonal)

}  // namespace cdpm
