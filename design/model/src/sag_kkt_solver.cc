// The sag-compensated IK's KKT Newton in the cable lengths (sag_kkt_solver.h).
#include "sag_kkt_solver.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "cdpm/design/tension_distribution.h"
#include "cdpm/runtime/input_error.h"
#include "model_internal.h"

namespace cdpm::detail {
namespace {

constexpr int kMaxNewtonIterations = 40;
constexpr int kMaxLineSearchCuts = 30;
constexpr double kLeastTensionMargin = 1e-4;  // a raised bound is (1 + margin) × least tension

}  // namespace

bool EvaluateCable(const Eigen::Vector3d& anchor, const Eigen::Vector3d& p, double L,
                   const CableSpec& spec, const CableState* guess, CableState* out) {
  if (!(L > 0) || !std::isfinite(L)) return false;
  try {
    const Eigen::Vector3d tau_guess = guess ? Eigen::Vector3d(-guess->f) : Eigen::Vector3d::Zero();
    out->chain = SolveCableChain(anchor, p, L, spec, guess ? &tau_guess : nullptr);
  } catch (const InputError&) {
    return false;
  }
  out->f = out->chain.force_on_end;
  out->df = out->chain.dforce_on_end_dlength;
  out->T = out->f.norm();
  if (!(out->T > 0) || !out->df.allFinite()) return false;
  out->u = out->f / out->T;
  out->slope = out->u.dot(out->df);
  out->du = (out->df - out->u * out->slope) / out->T;
  return true;
}

SagKktSolver::SagKktSolver(const FeModel& model, const Eigen::Vector3d& p, const Eigen::Vector3d& load)
    : model_(model), p_(p), load_(load), N_(model.num_cables()) {
  lo_ = Eigen::VectorXd::Constant(N_, model.robot().tension_min);
  hi_ = Eigen::VectorXd::Constant(N_, model.robot().tension_max);
  raised_at_.assign(N_, -1.0);
}

CableSpec SagKktSolver::Spec(int i, double s) const {
  CableSpec spec = detail::CableSpecOf(model_, i);
  spec.mass_per_length *= s;
  return spec;
}

Eigen::Vector3d SagKktSolver::Load(const Eigen::VectorXd& L, double s) const {
  return load_ + s * (detail::EeNodeWeight(model_, L) - model_.robot().ee_mass * model_.gravity()) *
                     Eigen::Vector3d::UnitZ();
}

bool SagKktSolver::EvaluateAll(const Eigen::VectorXd& L, double s,
                               const std::vector<CableState>* guess,
                               std::vector<CableState>* out) const {
  out->resize(N_);
  for (int i = 0; i < N_; ++i) {
    if (!EvaluateCable(model_.anchor(i), p_, L[i], Spec(i, s), guess ? &(*guess)[i] : nullptr, &(*out)[i])) {
      return false;
    }
  }
  return true;
}

Eigen::VectorXd SagKktSolver::Residual(const std::vector<CableState>& c, const Eigen::VectorXd& L,
                                       const Eigen::Vector3d& lambda, double s) const {
  Eigen::VectorXd r(N_ + 3);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int i = 0; i < N_; ++i) {
    r[i] = c[i].T - (active_[i] < 0 ? lo_[i] : active_[i] > 0 ? hi_[i] : c[i].u.dot(lambda));
    sum += c[i].f;
  }
  r.tail<3>() = sum - Load(L, s);
  return r;
}

double SagKktSolver::LeastTension(int i, double s, double L_taut, double L_beyond,
                                  const CableState& at_taut) const {
  double a = L_taut, b = L_beyond, least = at_taut.T;
  CableState guess = at_taut, trial;
  for (int it = 0; it < 200 && std::abs(b - a) > 1e-13 * a; ++it) {
    const double mid = 0.5 * (a + b);
    if (EvaluateCable(model_.anchor(i), p_, mid, Spec(i, s), &guess, &trial) && trial.slope < 0) {
      a = mid, least = trial.T, guess = trial;
    } else {
      b = mid;
    }
  }
  return least;
}

bool SagKktSolver::FindFold(int i, double s, const CableState& c_i, double* least) const {
  const double limit = 10.0 * (model_.anchor(i) - p_).norm();
  CableState a = c_i, trial;
  double L_a = L_[i], dL = 1e-6 * L_[i];
  for (int it = 0; it < 80 && L_a + dL < limit; ++it, dL *= 2) {
    if (!EvaluateCable(model_.anchor(i), p_, L_a + dL, Spec(i, s), &a, &trial) || !(trial.slope < 0)) {
      *least = LeastTension(i, s, L_a, L_a + dL, a);
      return true;
    }
    L_a += dL;
    a = trial;
  }
  return false;
}

double SagKktSolver::RoundoffFloor() const {
  double scale = p_.cwiseAbs().maxCoeff(), stiffness = 0.0;
  for (int i = 0; i < N_; ++i) {
    scale = std::max(scale, model_.anchor(i).cwiseAbs().maxCoeff());
    stiffness = std::max(stiffness, model_.axial_stiffness(i) / model_.ElementLength(L_, i));
  }
  return 64 * std::numeric_limits<double>::epsilon() * stiffness * std::max(scale, 1.0);
}

bool SagKktSolver::Newton(double s, std::string* failure) {
  std::vector<CableState> c;
  if (!EvaluateAll(L_, s, cables_.size() == size_t(N_) ? &cables_ : nullptr, &c)) {
    *failure = "no taut chain at the start";
    return false;
  }
  active_ = Eigen::VectorXi::Zero(N_);
  for (int i = 0; i < N_; ++i) {
    const double t = c[i].u.dot(lambda_);
    active_[i] = t < lo_[i] ? -1 : (t > hi_[i] ? 1 : 0);
  }
  for (int round = 0; round < 2 * N_ + 4; ++round) {
    if (!InnerNewton(s, failure)) return false;
    const Eigen::VectorXi previous = active_;
    for (int i = 0; i < N_; ++i) {
      const double t = cables_[i].u.dot(lambda_);
      const double tol = TensionBoundTolerance(lo_[i], hi_[i]);
      if (active_[i] == 0) {
        active_[i] = t < lo_[i] - tol ? -1 : (t > hi_[i] + tol ? 1 : 0);
      } else if ((active_[i] < 0 && t > lo_[i] + tol) || (active_[i] > 0 && t < hi_[i] - tol)) {
        active_[i] = 0;
      }
    }
    if (active_ == previous) return true;
  }
  *failure = "the active set of the tension bounds did not settle";
  return false;
}

bool SagKktSolver::InnerNewton(double s, std::string* failure) {
  std::vector<CableState> c, trial_c;
  if (!EvaluateAll(L_, s, cables_.size() == size_t(N_) ? &cables_ : nullptr, &c)) {
    *failure = "no taut chain at the start";
    return false;
  }
  for (int i = 0; i < N_; ++i) {
    if (!(c[i].slope < 0)) {
      *failure = CableName(i) + " starts on its hanging branch";
      return false;
    }
  }
  Eigen::VectorXd r = Residual(c, L_, lambda_, s);
  double previous = std::numeric_limits<double>::infinity();
  for (int it = 0;; ++it) {
    double scale = std::max(load_.cwiseAbs().maxCoeff(), 1.0);
    for (const CableState& ci : c) scale = std::max(scale, ci.T);
    const double rn = r.cwiseAbs().maxCoeff();
    // Converged; or at the round-off floor of the chains' forces once Newton stops paying.
    if (rn <= 1e-12 * scale || (rn <= 1e-9 * scale && !(rn < 0.5 * previous))) {
      cables_ = std::move(c);
      return true;
    }
    if (it == kMaxNewtonIterations) {
      *failure = "no convergence in " + std::to_string(kMaxNewtonIterations) +
                 " Newton iterations (residual " + FormatNumber(rn) + " N)";
      return false;
    }
    previous = rn;
    ++iterations_;
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(N_ + 3, N_ + 3);
    for (int i = 0; i < N_; ++i) {
      const bool free = active_[i] == 0;
      J(i, i) = c[i].slope - (free ? lambda_.dot(c[i].du) : 0.0);
      if (free) J.block<1, 3>(i, N_) = -c[i].u.transpose();
      J.block<3, 1>(N_, i) = c[i].df - 0.5 * s * model_.mass_per_length(i) * model_.gravity() /
                                            model_.elements_per_cable() * Eigen::Vector3d::UnitZ();
    }
    // Fewer than 3 free cables leave λ partly undetermined: the minimum-norm step.
    // Columns scaled to unit norm (∂/∂L ~ EA/L, ∂/∂λ ~ 1).
    Eigen::VectorXd column_scale(N_ + 3);
    for (int j = 0; j < N_ + 3; ++j) {
      const double norm = J.col(j).norm();
      column_scale[j] = norm > 0 ? 1.0 / norm : 1.0;
    }
    const Eigen::VectorXd step =
        column_scale.asDiagonal() *
        Eigen::MatrixXd(J * column_scale.asDiagonal()).completeOrthogonalDecomposition().solve(-r);
    if (!step.allFinite()) {
      *failure = "singular KKT Jacobian";
      return false;
    }
    double alpha = 1.0;
    bool accepted = false;
    int fold_cable = -1;
    Eigen::VectorXd trial_L;
    Eigen::Vector3d trial_lambda;
    Eigen::VectorXd trial_r;
    for (int cut = 0; cut <= kMaxLineSearchCuts; ++cut, alpha *= 0.5) {
      trial_L = L_ + alpha * step.head(N_);
      trial_lambda = lambda_ + alpha * step.tail<3>();
      // Cable by cable: a cable whose trial is not taut (past its fold, or no taut chain).
      trial_c.resize(N_);
      int crossed = -1;
      for (int i = 0; i < N_ && crossed < 0; ++i) {
        if (!EvaluateCable(model_.anchor(i), p_, trial_L[i], Spec(i, s), &c[i], &trial_c[i]) ||
            !(trial_c[i].slope < 0)) {
          crossed = i;
        }
      }
      if (crossed >= 0) {
        if (step[crossed] <= 0) continue;
        if (cut == 0 && raised_at_[crossed] != s) fold_cable = crossed;
        continue;
      }
      trial_r = Residual(trial_c, trial_L, trial_lambda, s);
      if (trial_r.norm() <= (1.0 - 1e-4 * alpha) * r.norm()) {
        accepted = true;
        break;
      }
    }
    if (fold_cable >= 0) {
      // The full step takes this cable past its fold: its EE-end tension cannot be as low as
      // the criterion asks. Its bound becomes (1 + margin) × its least tension (exact fold).
      const int i = fold_cable;
      const double L_beyond = L_[i] + step[i];
      const double least = LeastTension(i, s, L_[i], L_beyond, c[i]);
      raised_at_[i] = s;
      const double bound = (1.0 + kLeastTensionMargin) * least;
      if (bound > lo_[i]) lo_[i] = bound;
      if (lo_[i] > hi_[i]) {
        *failure = "";
        infeasible_ = CableName(i) + " needs an EE-end tension of at least " + FormatNumber(least) +
                      " N there (its own weight), above T_max = " + FormatNumber(hi_[i]) + " N";
        return false;
      }
      r = Residual(c, L_, lambda_, s);
      previous = std::numeric_limits<double>::infinity();
      continue;
    }
    if (!accepted && rn <= std::max(1e-9 * scale, RoundoffFloor())) {
      cables_ = std::move(c);  // at the round-off floor: no step can reduce the residual
      return true;
    }
    if (!accepted) {
      // A cable asked for less EE-end tension than its weight allows sits at its fold, where
      // Newton stalls: find the fold and raise that cable's bound to it.
      bool raised = false;
      for (int i = 0; i < N_; ++i) {
        const double target = active_[i] < 0 ? lo_[i] : active_[i] > 0 ? hi_[i] : c[i].u.dot(lambda_);
        if (!(c[i].T > target) || raised_at_[i] == s) continue;
        double least = 0.0;
        if (!FindFold(i, s, c[i], &least) || !(least > target)) continue;
        raised_at_[i] = s;
        lo_[i] = std::max(lo_[i], (1.0 + kLeastTensionMargin) * least);
        if (lo_[i] > hi_[i]) {
          infeasible_ = CableName(i) + " needs an EE-end tension of at least " + FormatNumber(least) +
                        " N there (its own weight), above T_max = " + FormatNumber(hi_[i]) + " N";
          *failure = infeasible_;
          return false;
        }
        if (active_[i] == 0 && c[i].u.dot(lambda_) < lo_[i]) active_[i] = -1;
        raised = true;
      }
      if (raised) {
        r = Residual(c, L_, lambda_, s);
        previous = std::numeric_limits<double>::infinity();
        continue;
      }
      *failure = "the line search failed (residual " + FormatNumber(rn) + " N)";
      return false;
    }
    L_ = trial_L;
    lambda_ = trial_lambda;
    c.swap(trial_c);
    r = trial_r;
  }
}

}  // namespace cdpm::detail
