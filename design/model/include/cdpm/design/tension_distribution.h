#pragma once
// The tension distribution of the seed's inverse kinematics (docs/model.md §3):
//   minimise Σ T_i²  subject to  W·T = w,  T_min <= T_i <= T_max,
// solved exactly (active-set enumeration by increasing number of active bounds; the first KKT
// point found is the unique optimum of this strictly convex QP).
#include <Eigen/Core>
#include <string>

namespace cdpm {

enum class TensionStatus { kOptimal, kInfeasible };

struct TensionDistribution {
  TensionStatus status = TensionStatus::kInfeasible;
  Eigen::VectorXd tensions;   // N [N] (the minimum-norm unbounded solution when infeasible)
  Eigen::VectorXi active;     // N: −1 at T_min, +1 at T_max, 0 free
  Eigen::Vector3d multiplier = Eigen::Vector3d::Zero();  // λ of the KKT point, T = clamp(Wᵀλ) [N]
  std::string message;        // names the violated limit and cable when infeasible
};

// The one rule for "within the tension limits" used by the IK, the synthesis and the validation:
// a tension violates [T_min, T_max] only beyond kTensionBoundRelativeTolerance × the bound scale
// max(|T_min|, |T_max|) [N] (the solvers' tensions carry round-off of that order, e.g.
// 49.9999999988 N for a cable at T_min = 50 N). docs/model.md §3.
constexpr double kTensionBoundRelativeTolerance = 1e-9;
double TensionBoundTolerance(double tension_min, double tension_max);  // [N]
bool TensionWithinLimits(double tension, double tension_min, double tension_max);

// W: 3 × N unit directions (EE towards anchor) [-]; wrench w: 3 [N].
TensionDistribution DistributeTensions(const Eigen::Matrix3Xd& W, const Eigen::Vector3d& w,
                                       double tension_min, double tension_max);
// Per-cable bounds lo, hi: N each [N], lo <= hi.
TensionDistribution DistributeTensions(const Eigen::Matrix3Xd& W, const Eigen::Vector3d& w,
                                       const Eigen::VectorXd& tension_min,
                                       const Eigen::VectorXd& tension_max);

}  // namespace cdpm
