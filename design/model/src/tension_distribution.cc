#include "cdpm/design/tension_distribution.h"

#include <Eigen/Cholesky>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <functional>

#include "cdpm/runtime/demand.h"
#include "model_internal.h"

namespace cdpm {
namespace {

// KKT of min ½|T|² s.t. W T = w, lo <= T <= hi: T = clamp(Wᵀλ) and W T = w. For an active set
// (−1 lo, +1 hi, 0 free) with at least 3 free cables of full rank, λ solves
// (W_F W_Fᵀ) λ = w − W_B T_B. Returns true and fills *T when that point satisfies the KKT conditions.
bool SolveActiveSet(const Eigen::Matrix3Xd& W, const Eigen::Vector3d& w, const Eigen::VectorXd& lo,
                    const Eigen::VectorXd& hi, const Eigen::VectorXi& active, Eigen::VectorXd* T,
                    Eigen::Vector3d* multiplier) {
  const int N = static_cast<int>(W.cols());
  Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = w;
  int num_free = 0;
  for (int i = 0; i < N; ++i) {
    if (active[i] == 0) {
      normal += W.col(i) * W.col(i).transpose();
      ++num_free;
    } else {
      rhs -= W.col(i) * (active[i] < 0 ? lo[i] : hi[i]);
    }
  }
  if (num_free < 3) return false;
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(normal);
  // Rank test relative to the directions' scale (unit vectors: trace = num_free).
  if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 1e-12 * num_free)) return false;
  const Eigen::Vector3d lambda = ldlt.solve(rhs);
  *multiplier = lambda;
  const double tol = 1e-10 * std::max({hi.maxCoeff(), w.norm(), 1.0});
  T->resize(N);
  for (int i = 0; i < N; ++i) {
    const double t = W.col(i).dot(lambda);
    if (active[i] == 0) {
      if (t < lo[i] - tol || t > hi[i] + tol) return false;
      (*T)[i] = std::clamp(t, lo[i], hi[i]);
    } else if (active[i] < 0) {
      if (t > lo[i] + tol) return false;  // multiplier lo − uᵀλ must be >= 0
      (*T)[i] = lo[i];
    } else {
      if (t < hi[i] - tol) return false;
      (*T)[i] = hi[i];
    }
  }
  return true;
}

}  // namespace

double TensionBoundTolerance(double tension_min, double tension_max) {
  return kTensionBoundRelativeTolerance * std::max(std::abs(tension_min), std::abs(tension_max));
}

bool TensionWithinLimits(double tension, double tension_min, double tension_max) {
  const double tol = TensionBoundTolerance(tension_min, tension_max);
  return tension >= tension_min - tol && tension <= tension_max + tol;
}

TensionDistribution DistributeTensions(const Eigen::Matrix3Xd& W, const Eigen::Vector3d& w,
                                       double lo, double hi) {
  const int N = static_cast<int>(W.cols());
  return DistributeTensions(W, w, Eigen::VectorXd::Constant(N, lo), Eigen::VectorXd::Constant(N, hi));
}

TensionDistribution DistributeTensions(const Eigen::Matrix3Xd& W, const Eigen::Vector3d& w,
                                       const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
  const int N = static_cast<int>(W.cols());
  CDPM_DEMAND(N >= 1 && lo.size() == N && hi.size() == N && (lo.array() <= hi.array()).all());
  TensionDistribution result;
  Eigen::VectorXi active = Eigen::VectorXi::Zero(N);

  // 1. Semismooth Newton on the active set (T = clamp(Wᵀλ)): usually exact in 1–3 steps.
  for (int step = 0; step < 2 * N + 2; ++step) {
    Eigen::VectorXd T;
    if (SolveActiveSet(W, w, lo, hi, active, &T, &result.multiplier)) {
      result.status = TensionStatus::kOptimal;
      result.tensions = T;
      result.active = active;
      return result;
    }
    // Guess the next active set from the free solution of the current one.
    Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
    Eigen::Vector3d rhs = w;
    int num_free = 0;
    for (int i = 0; i < N; ++i) {
      if (active[i] == 0) normal += W.col(i) * W.col(i).transpose(), ++num_free;
      else rhs -= W.col(i) * (active[i] < 0 ? lo[i] : hi[i]);
    }
    if (num_free < 3) break;
    const Eigen::Vector3d lambda = normal.ldlt().solve(rhs);
    Eigen::VectorXi next(N);
    for (int i = 0; i < N; ++i) {
      const double t = W.col(i).dot(lambda);
      next[i] = t < lo[i] ? -1 : (t > hi[i] ? 1 : 0);
    }
    if (next == active) break;
    active = next;
  }

  // 2. Exact enumeration by increasing number of active bounds; the first KKT point is the
  //    unique optimum of the strictly convex problem, and none means infeasible.
  for (int num_active = 0; num_active <= N - 3; ++num_active) {
    std::function<bool(int, int)> place = [&](int from, int left) -> bool {
      if (left == 0) {
        Eigen::VectorXd T;
        if (!SolveActiveSet(W, w, lo, hi, active, &T, &result.multiplier)) return false;
        result.status = TensionStatus::kOptimal;
        result.tensions = T;
        result.active = active;
        return true;
      }
      for (int i = from; i <= N - left; ++i) {
        for (int side : {-1, 1}) {
          active[i] = side;
          if (place(i + 1, left - 1)) return true;
          active[i] = 0;
        }
      }
      return false;
    };
    active.setZero();
    if (place(0, num_active)) return result;
  }

  // Infeasible: report the minimum-norm unbounded distribution and its worst violation.
  result.status = TensionStatus::kInfeasible;
  result.active = Eigen::VectorXi::Zero(N);
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(Eigen::MatrixXd(W), Eigen::ComputeThinU | Eigen::ComputeThinV);
  result.tensions = svd.solve(Eigen::VectorXd(w));
  if (svd.rank() < 3) {
    result.message = "the cable directions span only " + std::to_string(svd.rank()) +
                     " dimension(s): they cannot balance a general load";
    return result;
  }
  int worst = 0;
  double worst_violation = -1.0;
  for (int i = 0; i < N; ++i) {
    const double t = result.tensions[i];
    const double violation = std::max(lo[i] - t, t - hi[i]);
    if (violation > worst_violation) worst_violation = violation, worst = i;
  }
  const double t = result.tensions[worst];
  result.message = "no tensions within the limits balance the load; the minimum-norm distribution "
                   "needs cable " + std::to_string(worst) + " at " + detail::FormatNumber(t) + " N (" +
                   (t < lo[worst] ? "below its T_min = " + detail::FormatNumber(lo[worst])
                                  : "above its T_max = " + detail::FormatNumber(hi[worst])) + " N)";
  return result;
}

}  // namespace cdpm
