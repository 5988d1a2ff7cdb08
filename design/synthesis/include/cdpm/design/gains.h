#pragma once
// Static output-feedback gains of the vibration controller (docs/model.md §5):
//   rate:   ΔL̇ (commanded) = −K_T ΔT − K_L ΔL,     length: ΔL (commanded) = −K_T ΔT,
// ΔT = EE-end tension variations [N], ΔL = winch length variations [m].
// Sign: D_ii = ∂T_i/∂L_i < 0, so the tension feedback that damps (pay cable out when its tension
// rises, ΔL̇_i = +g ΔT_i, g > 0, integral force feedback) is K_T = −g·I: damping gains have a
// NEGATIVE diagonal in this convention.
#include <Eigen/Core>

namespace cdpm {

struct Gains {
  // N × N. Row i: cable i's command per newton of each cable's tension variation;
  // [m/(s·N)] for rate, [m/N] for length.
  Eigen::MatrixXd K_T;
  // N, the diagonal of the leak gain [1/s] (rate only, > 0 in a design); zeros for length.
  Eigen::VectorXd K_L;

  int num_cables() const { return static_cast<int>(K_T.rows()); }
  // Throws InputError naming `where` if the sizes do not match N or an entry is not finite.
  void Validate(int num_cables, const char* where = "gains") const;
};

enum class GainStructure { kFull, kDiagonal };  // structure of K_T (K_L is always diagonal)

}  // namespace cdpm
