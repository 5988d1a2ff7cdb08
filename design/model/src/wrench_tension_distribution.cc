#include "cdpm/design/wrench_tension_distribution.h"

#include <Eigen/Cholesky>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <functional>

#include "cdpm/runtime/demand.h"
#include "model_internal.h"

namespace cdpm {
namespace {

struct Problem {
  const Eigen::MatrixXd& W;
  const Eigen::VectorXd& w;
  const Eigen::VectorXd& lo;
  const Eigen::VectorXd& hi;
};

// The free set's normal equations (W_F W_Fᵀ) λ = w − W_B T_B; false when fewer than d free cables
// or rank-deficient.
bool FreeMultiplier(const Problem& p, const Eigen::VectorXi& active, Eigen::VectorXd* lambda) {
  const int d = static_cast<int>(p.W.rows()), N = static_cast<int>(p.W.cols());
  Eigen::MatrixXd normal = Eigen::MatrixXd::Zero(d, d);
  Eigen::VectorXd rhs = p.w;
  int num_free = 0;
  for (int i = 0; i < N; ++i) {
    if (active[i] == 0) {
      normal += p.W.col(i) * p.W.col(i).transpose();
      ++num_free;
    } else {
      rhs -= p.W.col(i) * (active[i] < 0 ? p.lo[i] : p.hi[i]);
    }
  }
  if (num_free < d) return false;
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(normal);
  const double scale = std::max(normal.trace(), 1e-300);
  if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 1e-12 * scale)) return false;
  *lambda = ldlt.solve(rhs);
  return true;
}

// The KKT point of an active set: T = clamp(Wᵀλ), multipliers of the bounds of the right sign.
bool SolveActiveSet(const Problem& p, const Eigen::VectorXi& active, Eigen::VectorXd* T,
                    Eigen::VectorXd* multiplier) {
  Eigen::VectorXd lambda;
  if (!FreeMultiplier(p, active, &lambda)) return false;
  const int N = static_cast<int>(p.W.cols());
  const double tol = 1e-10 * std::max({p.hi.maxCoeff(), p.w.norm(), 1.0});
  T->resize(N);
  for (int i = 0; i < N; ++i) {
    const double t = p.W.col(i).dot(lambda);
    if (active[i] == 0) {
      if (t < p.lo[i] - tol || t > p.hi[i] + tol) return false;
      (*T)[i] = std::clamp(t, p.lo[i], p.hi[i]);
    } else if (active[i] < 0) {
      if (t > p.lo[i] + tol) return false;
      (*T)[i] = p.lo[i];
    } else {
      if (t < p.hi[i] - tol) return false;
      (*T)[i] = p.hi[i];
    }
  }
  *multiplier = lambda;
  return true;
}

}  // namespace

WrenchTensionDistribution DistributeWrenchTensions(const Eigen::MatrixXd& W, const Eigen::VectorXd& w,
                                                   const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
  const int d = static_cast<int>(W.rows()), N = static_cast<int>(W.cols());
  CDPM_DEMAND(d >= 1 && N >= 1 && w.size() == d && lo.size() == N && hi.size() == N &&
              (lo.array() <= hi.array()).all());
  const Problem p{W, w, lo, hi};
  WrenchTensionDistribution result;
  Eigen::VectorXi active = Eigen::VectorXi::Zero(N);
  auto accept = [&](const Eigen::VectorXd& T, const Eigen::VectorXd& lambda) {
    result.status = TensionStatus::kOptimal;
    result.tensions = T;
    result.active = active;
    result.multiplier = lambda;
  };

  // 1. Semismooth Newton on the active set: usually exact in a few steps.
  for (int step = 0; step < 2 * N + 2; ++step) {
    Eigen::VectorXd T, lambda;
    if (SolveActiveSet(p, active, &T, &lambda)) {
      accept(T, lambda);
      return result;
    }
    if (!FreeMultiplier(p, active, &lambda)) break;
    Eigen::VectorXi next(N);
    for (int i = 0; i < N; ++i) {
      const double t = W.col(i).dot(lambda);
      next[i] = t < lo[i] ? -1 : (t > hi[i] ? 1 : 0);
    }
    if (next == active) break;
    active = next;
  }

  // 2. Exact enumeration by increasing number of active bounds.
  for (int num_active = 0; num_active <= N - d; ++num_active) {
    std::function<bool(int, int)> place = [&](int from, int left) -> bool {
      if (left == 0) {
        Eigen::VectorXd T, lambda;
        if (!SolveActiveSet(p, active, &T, &lambda)) return false;
        accept(T, lambda);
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

  result.status = TensionStatus::kInfeasible;
  result.active = Eigen::VectorXi::Zero(N);
  result.multiplier = Eigen::VectorXd::Zero(d);
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(W, Eigen::ComputeThinU | Eigen::ComputeThinV);
  result.tensions = svd.solve(w);
  if (svd.rank() < d) {
    result.message = "the cable wrenches span only " + std::to_string(svd.rank()) + " of " +
                     std::to_string(d) + " dimensions: they cannot balance a general load";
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
