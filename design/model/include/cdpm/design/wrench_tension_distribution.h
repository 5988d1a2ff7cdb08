#pragma once
// The tension distribution for a wrench of any dimension d (6 for a rigid platform,
// docs/model.md §9; tension_distribution.h is the point mass's, d = 3, kept as it is so that its
// figures do not change):
//   minimise Σ T_i²  subject to  W·T = w,  T_min <= T_i <= T_max,
// solved exactly (a semismooth Newton on the active set, then active-set enumeration by increasing
// number of active bounds: the first KKT point is the unique optimum of the strictly convex QP).
#include <Eigen/Core>
#include <string>

#include "cdpm/design/tension_distribution.h"

namespace cdpm {

struct WrenchTensionDistribution {
  TensionStatus status = TensionStatus::kInfeasible;
  Eigen::VectorXd tensions;    // N [N] (the minimum-norm unbounded solution when infeasible)
  Eigen::VectorXi active;      // N: −1 at T_min, +1 at T_max, 0 free
  Eigen::VectorXd multiplier;  // d: λ of the KKT point, T = clamp(Wᵀλ)
  std::string message;         // names the violated limit and cable when infeasible
};

// W: d × N (columns: the unit wrench of every cable); w: d; bounds lo <= hi, N each [N].
// Columns whose rows have different units (force, moment) should be scaled by the caller so the
// rank test (relative 1e-12 on the normal matrix) is meaningful.
WrenchTensionDistribution DistributeWrenchTensions(const Eigen::MatrixXd& W, const Eigen::VectorXd& w,
                                                   const Eigen::VectorXd& tension_min,
                                                   const Eigen::VectorXd& tension_max);

}  // namespace cdpm
