#pragma once
// Diagonal similarity scaling by powers of 2 that equalises row and column norms (the
// Parlett–Reinsch balancing of LAPACK's dgebal, without permutations): A ← S⁻¹ A S, exactly,
// so eigenvalues are unchanged but their rounding errors scale with the balanced norm. Used
// before the closed loop's eigen- and Schur decompositions, whose rows are widely spread (fast
// axial modes next to slow winch states).
#include <Eigen/Core>

namespace cdpm::detail {

// *a ← S⁻¹ A S with S = diag(*scale) (powers of 2).
void Balance(Eigen::MatrixXd* a, Eigen::VectorXd* scale);

}  // namespace cdpm::detail
