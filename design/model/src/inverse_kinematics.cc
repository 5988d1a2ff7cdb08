#include "cdpm/design/inverse_kinematics.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "cdpm/design/cable_chain.h"
#include "cdpm/design/enum_names.h"
#include "cdpm/design/tension_distribution.h"
#include "cdpm/runtime/input_error.h"
#include "model_internal.h"

namespace cdpm {
namespace {

using detail::FormatNumber;
using detail::FormatVector;

constexpr int kMaxNewtonIterations = 40;
constexpr int kMaxLineSearchCuts = 30;
constexpr double kLeastTensionMargin = 1e-4;  // a raised bound is (1 + margin) × least tension
// A sag result is accepted when the criterion's relative KKT residual and the EE error are below
// these (docs/modes-command.md, "certificate").
constexpr double kKktTolerance = 1e-8;
constexpr double kEeTolerance = 1e-9;  // [m]

[[noreturn]] void Unreachable(const Eigen::Vector3d& p, const std::string& why) {
  throw InputError("inverse kinematics: p = " + FormatVector(p) + " m is unreachable: " + why);
}

std::string CableName(int i) { return "cable " + std::to_string(i); }

// Cable i as an exact chain from its anchor to the EE held at p, with unstressed length L.
struct CableState {
  CableChain chain;
  Eigen::Vector3d f;   // force on the EE [N]
  Eigen::Vector3d df;  // ∂f/∂L [N/m]
  double T = 0.0;      // |f| [N]
  double slope = 0.0;  // ∂|f|/∂L [N/m]; < 0 on the taut branch
  Eigen::Vector3d u;   // f/|f|
  Eigen::Vector3d du;  // ∂u/∂L [1/m]
};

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

// The KKT system of the sag-compensated IK (inverse_kinematics.h) at a cable-weight scale s:
// unknowns L (N) and λ (3); residual R_i = |f_i| − clamp(u_iᵀλ, lo_i, hi_i), R_eq = Σ f_i − w(L).
class SagKktSolver {
 public:
  SagKktSolver(const FeModel& model, const Eigen::Vector3d& p, const Eigen::Vector3d& load)
      : model_(model), p_(p), load_(load), N_(model.num_cables()) {
    lo_ = Eigen::VectorXd::Constant(N_, model.robot().tension_min);
    hi_ = Eigen::VectorXd::Constant(N_, model.robot().tension_max);
    raised_at_.assign(N_, -1.0);
  }

  CableSpec Spec(int i, double s) const {
    CableSpec spec = detail::CableSpecOf(model_, i);
    spec.mass_per_length *= s;
    return spec;
  }

  // Load with the EE node's share of the cables' weight at scale s, w(L) [N].
  Eigen::Vector3d Load(const Eigen::VectorXd& L, double s) const {
    return load_ + s * (detail::EeNodeWeight(model_, L) - model_.robot().ee_mass * model_.gravity()) *
                       Eigen::Vector3d::UnitZ();
  }

  bool EvaluateAll(const Eigen::VectorXd& L, double s, const std::vector<CableState>* guess,
                   std::vector<CableState>* out) const {
    out->resize(N_);
    for (int i = 0; i < N_; ++i) {
      if (!EvaluateCable(model_.anchor(i), p_, L[i], Spec(i, s), guess ? &(*guess)[i] : nullptr, &(*out)[i])) {
        return false;
      }
    }
    return true;
  }

  Eigen::VectorXd Residual(const std::vector<CableState>& c, const Eigen::VectorXd& L,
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

  // The cable's fold (least EE-end tension at p) between L_taut (slope < 0) and L_beyond (slope
  // >= 0 or no taut chain), by bisection on the sign of the slope; returns the least tension.
  double LeastTension(int i, double s, double L_taut, double L_beyond, const CableState& at_taut) const {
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

  // Searches forward in L from the taut state c_i for cable i's fold; true with its least
  // EE-end tension at p when found within 10 chords.
  bool FindFold(int i, double s, const CableState& c_i, double* least) const {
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

  // The force residual that round-off alone leaves in the chains: positions carry eps·|x|
  // errors, multiplied by the largest element stiffness EA/l (as static_equilibrium.cc).
  double RoundoffFloor() const {
    double scale = p_.cwiseAbs().maxCoeff(), stiffness = 0.0;
    for (int i = 0; i < N_; ++i) {
      scale = std::max(scale, model_.anchor(i).cwiseAbs().maxCoeff());
      stiffness = std::max(stiffness, model_.axial_stiffness(i) / model_.ElementLength(L_, i));
    }
    return 64 * std::numeric_limits<double>::epsilon() * stiffness * std::max(scale, 1.0);
  }

  // Active-set loop at scale s from (L_, lambda_): for a fixed active set the KKT system is
  // smooth (InnerNewton); then the sign conditions of the QP's KKT point are checked and the set
  // updated, as the tension distribution does. True on convergence.
  bool Newton(double s, std::string* failure) {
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

  // Newton with a line search on the smooth KKT system of the current active set.
  bool InnerNewton(double s, std::string* failure) {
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

  const FeModel& model_;
  Eigen::Vector3d p_, load_;
  int N_;
  Eigen::VectorXd lo_, hi_;
  std::vector<double> raised_at_;  // the weight scale s at which cable i's bound was last raised
  Eigen::VectorXd L_;
  Eigen::Vector3d lambda_ = Eigen::Vector3d::Zero();
  std::vector<CableState> cables_;
  Eigen::VectorXi active_;  // N: −1 at lo, +1 at hi, 0 free
  int iterations_ = 0;
  std::string infeasible_;  // set when a cable's least tension exceeds T_max
};

constexpr int kMaxFixedPointIterations = 100;
constexpr int kMaxLengthIterations = 60;

// Fallback (the previous method, docs/model.md §3): the frozen-direction fixed point.
// EE-end tension of cable i from its anchor to p with unstressed length L; +inf when the chain has
// no taut equilibrium there (a slack element: the cable is far too long).
double EeEndTension(const FeModel& model, int i, const Eigen::Vector3d& p, double L, CableChain* chain,
                    const Eigen::Vector3d* tension_guess = nullptr) {
  try {
    *chain = SolveCableChain(model.anchor(i), p, L, detail::CableSpecOf(model, i), tension_guess);
    return chain->tension_ee_end();
  } catch (const InputError&) {
    return std::numeric_limits<double>::infinity();
  }
}

// The least EE-end tension cable i can have at p (over all lengths): golden-section search of the
// unimodal |τ_n(L)| (it falls while sag takes up length, then rises as the loop deepens) on
// [L_taut, L_right].
double LeastEeEndTension(const FeModel& model, int i, const Eigen::Vector3d& p, double L_taut,
                         double L_right) {
  constexpr double kGolden = 0.6180339887498949;
  CableChain scratch;
  double a = L_taut, b = L_right;
  double c = b - kGolden * (b - a), d = a + kGolden * (b - a);
  double fc = EeEndTension(model, i, p, c, &scratch), fd = EeEndTension(model, i, p, d, &scratch);
  for (int it = 0; it < 80 && b - a > 1e-12 * b; ++it) {
    if (fc < fd) {
      b = d, d = c, fd = fc;
      c = b - kGolden * (b - a);
      fc = EeEndTension(model, i, p, c, &scratch);
    } else {
      a = c, c = d, fc = fd;
      d = a + kGolden * (b - a);
      fd = EeEndTension(model, i, p, d, &scratch);
    }
  }
  return std::min(fc, fd);
}

// Fits cable i from its anchor to p so that its last element carries `tension`: 1-D Newton on L
// (the taut branch, where the EE-end tension decreases with L), every step an exact chain.
// Returns false, with *least = the least EE-end tension the cable can have at p, when `tension`
// is below it.
bool FitCable(const FeModel& model, int i, const Eigen::Vector3d& p, double tension, double* L,
              CableChain* chain, double* least) {
  const double chord = (model.anchor(i) - p).norm();
  const double L_taut = chord / (1.0 + 2.0 * tension / model.axial_stiffness(i));  // tension > target
  auto below_least = [&](double L_right) {
    *least = LeastEeEndTension(model, i, p, std::min(L_taut, *L), L_right);
    return false;
  };
  // Warm start from the previous fit of this cable, if any.
  const bool warm = chain->element_tension.cols() == model.elements_per_cable();
  const Eigen::Vector3d previous = warm ? Eigen::Vector3d(-chain->force_on_end) : Eigen::Vector3d::Zero();
  if (!std::isfinite(EeEndTension(model, i, p, *L, chain, warm ? &previous : nullptr))) *L = L_taut;
  if (!std::isfinite(EeEndTension(model, i, p, *L, chain))) return below_least(*L);
  for (int it = 0;; ++it) {
    const Eigen::Vector3d tau = -chain->force_on_end;
    const double gap = tau.norm() - tension;
    if (std::abs(gap) <= 1e-12 * std::max(tension, 1.0)) return true;
    const double slope = tau.normalized().dot(-chain->dforce_on_end_dlength);  // d|τ_n|/dL
    // The chain's tension carries round-off of (EA/L)·eps·|x|: stop when the step in L is at
    // the 1e-12 level (the EE then sits at p to far better than 1e-9 m).
    if (slope < 0 && std::abs(gap / slope) <= 1e-12 * *L) return true;
    // Past the minimum of |τ_n(L)| while still above the target: the target is unreachable.
    if (!(slope < 0) && gap > 0) return below_least(*L);
    if (it == kMaxLengthIterations) {
      Unreachable(p, "cable " + std::to_string(i) + ": the length for an EE-end tension of " +
                         FormatNumber(tension) + " N did not converge");
    }
    double step = -gap / slope;
    // Halve steps that do not reduce the gap or leave no taut chain; keep L positive.
    for (int cut = 0;; ++cut) {
      if (cut == 40) return below_least(*L + 2 * step);
      const double trial_L = *L + step;
      step *= 0.5;
      CableChain trial;
      if (!(trial_L > 0) || !std::isfinite(EeEndTension(model, i, p, trial_L, &trial, &tau))) continue;
      if (std::abs(trial.tension_ee_end() - tension) < std::abs(gap) || std::abs(gap) < 1e-6 * tension) {
        *L = trial_L;
        *chain = std::move(trial);
        break;
      }
    }
  }
}

// Sag-compensated fixed point: T -> (chains with EE-end tensions T) -> directions of the last
// elements at p -> minimum-norm tensions for those directions (with the EE node's share of the
// cable weight added to the load). A hanging cable cannot have an arbitrarily small EE-end
// tension at p: a cable asked for less has its lower bound raised to 1.0001 × its least one.
// T, L: start (N each) and result; chains: the cables at the result.
void SagFixedPoint(const FeModel& model, const Eigen::Vector3d& p, const Eigen::Vector3d& load,
                   Eigen::VectorXd& lo, const Eigen::VectorXd& hi, Eigen::VectorXd* T_io,
                   Eigen::VectorXd* L_io, std::vector<CableChain>* chains_out) {
  const int N = model.num_cables();
  const double m = model.robot().ee_mass, g = model.gravity();
  Eigen::VectorXd& T = *T_io;
  Eigen::VectorXd& L = *L_io;
  Eigen::VectorXd chord(N);
  for (int i = 0; i < N; ++i) chord[i] = (model.anchor(i) - p).norm();
  Eigen::Matrix3Xd W(3, N);
  std::vector<CableChain>& chains = *chains_out;
  chains.resize(N);
  auto fit_all = [&] {
    for (int i = 0; i < N; ++i) {
      double least = 0.0;
      if (FitCable(model, i, p, T[i], &L[i], &chains[i], &least)) continue;
      lo[i] = std::max(lo[i], (1.0 + 1e-4) * least);
      if (lo[i] > hi[i]) {
        Unreachable(p, "cable " + std::to_string(i) + " needs an EE-end tension of at least " +
                           FormatNumber(least) + " N there (its own weight), above T_max = " +
                           FormatNumber(hi[i]) + " N");
      }
      T[i] = lo[i];
      // Restart on the taut branch (the search for the least tension went past it).
      L[i] = chord[i] / (1.0 + 2.0 * T[i] / model.axial_stiffness(i));
      if (!FitCable(model, i, p, T[i], &L[i], &chains[i], &least)) {
        Unreachable(p, "cable " + std::to_string(i) + " cannot reach it with an EE-end tension of " +
                           FormatNumber(T[i]) + " N (its least is " + FormatNumber(least) + " N)");
      }
    }
  };
  for (int it = 0;; ++it) {
    fit_all();
    for (int i = 0; i < N; ++i) W.col(i) = chains[i].force_on_end.normalized();
    const Eigen::Vector3d total_load = load + (detail::EeNodeWeight(model, L) - m * g) * Eigen::Vector3d::UnitZ();
    const TensionDistribution d = DistributeTensions(W, total_load, lo, hi);
    if (d.status != TensionStatus::kOptimal) {
      // Honest about the method's limit: W is frozen at the iterate's directions, which for very
      // heavy cables near their least tension may point too far down; other tensions may exist.
      Unreachable(p, "the sag-compensated iteration " + std::to_string(it) + " found " + d.message +
                         " (for the last elements' directions at its iterate; with very heavy "
                         "cables the point may still be reachable with other tensions)");
    }
    const Eigen::VectorXd& next = d.tensions;
    const double change = (next - T).cwiseAbs().maxCoeff();
    T = next;
    if (change <= 1e-10 * std::max(T.cwiseAbs().maxCoeff(), 1.0)) break;
    if (it == kMaxFixedPointIterations) {
      Unreachable(p, "the sag-compensated tensions did not converge (last change " +
                         FormatNumber(change) + " N)");
    }
  }
  fit_all();
}


IkCertificate Certify(const FeModel& model, const Eigen::Vector3d& p, IkMethod method,
                      const Equilibrium& eq, const Eigen::Matrix3Xd& W, const Eigen::Vector3d& w,
                      const Eigen::VectorXd& T, const Eigen::Vector3d& lambda,
                      const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
  const int N = model.num_cables();
  IkCertificate cert;
  cert.method = method == IkMethod::kMassless ? "massless" : "sag-kkt-newton";
  const Eigen::Vector3d ee = eq.ee_position();
  cert.ee_error_m = (ee - p).norm();
  Eigen::VectorXd natural(N);
  cert.active = Eigen::VectorXi::Zero(N);
  for (int i = 0; i < N; ++i) {
    natural[i] = T[i] - std::clamp(W.col(i).dot(lambda), lo[i], hi[i]);
    const double tol = TensionBoundTolerance(lo[i], hi[i]);
    cert.active[i] = T[i] <= lo[i] + tol ? -1 : (T[i] >= hi[i] - tol ? 1 : 0);
  }
  const double scale = std::max({T.cwiseAbs().maxCoeff(), w.cwiseAbs().maxCoeff(), 1e-300});
  cert.kkt_residual_rel = std::max(natural.cwiseAbs().maxCoeff(), (W * T - w).cwiseAbs().maxCoeff()) / scale;
  cert.length_to_chord.resize(N);
  cert.tension_slope.resize(N);
  for (int i = 0; i < N; ++i) {
    cert.length_to_chord[i] = eq.L[i] / (model.anchor(i) - ee).norm();
    CableState state;
    const bool ok = EvaluateCable(model.anchor(i), ee, eq.L[i], detail::CableSpecOf(model, i), nullptr, &state);
    cert.tension_slope[i] = ok ? state.slope : std::numeric_limits<double>::quiet_NaN();
    if (!(cert.tension_slope[i] < 0)) cert.hanging_cables.push_back(i);
  }
  cert.lower_bounds = lo;
  return cert;
}

// Certifies a sag configuration from its final FE equilibrium: the directions of the cables' last
// elements at the EE, the load with the EE node's share of the cable weight, λ of the criterion
// for those directions with bounds [lo, hi].
IkCertificate CertifySag(const FeModel& model, const Eigen::Vector3d& p, const Equilibrium& eq,
                         const Eigen::Vector3d& load, const Eigen::VectorXd& lo,
                         const Eigen::VectorXd& hi, Eigen::Vector3d* lambda);

// The frozen-direction fixed point from the massless solution (T0, L0) or the warm start's lengths,
// with the first release's continuation in the cable weight (1/8 .. 8/8) when the direct iteration
// fails. Its result is returned only when certified (taut branch, KKT residual <= kKktTolerance,
// EE error <= kEeTolerance); otherwise nothing.
std::optional<IkResult> SagByFixedPoint(const FeModel& model, const Eigen::Vector3d& p,
                                        const Eigen::Vector3d& load, const Eigen::VectorXd& lo,
                                        const Eigen::VectorXd& hi, const Eigen::VectorXd& T0,
                                        const Eigen::VectorXd& L0, const Equilibrium* warm_start,
                                        const EquilibriumOptions& options) {
  const int N = model.num_cables();
  Eigen::VectorXd T = T0, L = L0, lo_fp = lo;
  if (warm_start && warm_start->L.size() == N) L = warm_start->L;
  const Eigen::VectorXd L_start = L;
  std::vector<CableChain> chains;
  try {
    try {
      SagFixedPoint(model, p, load, lo_fp, hi, &T, &L, &chains);
    } catch (const InputError&) {
      T = T0;
      L = L_start;
      constexpr int kSteps = 8;
      for (int step = 1; step <= kSteps; ++step) {
        RobotDescription lighter = model.robot();
        for (auto& c : lighter.cables) c.mass_per_length *= double(step) / kSteps;
        SagFixedPoint(step == kSteps ? model : FeModel(lighter), p, load, lo_fp, hi, &T, &L, &chains);
      }
    }
    const Eigen::VectorXd x = detail::StateFromChains(model, chains);
    IkResult result;
    result.equilibrium = SolveEquilibrium(model, L, options, &x);
    Eigen::Vector3d lambda;
    result.certificate = CertifySag(model, p, result.equilibrium, load, lo_fp, hi, &lambda);
    result.certificate.method = "sag-fixed-point";
    for (int i = 0; i < N; ++i) {
      if (lo_fp[i] > lo[i]) result.certificate.raised_lower_bounds.push_back(i);
    }
    const IkCertificate& c = result.certificate;
    if (!c.hanging_cables.empty() || !(c.kkt_residual_rel <= kKktTolerance) ||
        !(c.ee_error_m <= kEeTolerance)) {
      return std::nullopt;
    }
    return result;
  } catch (const InputError&) {
    return std::nullopt;
  }
}

IkCertificate CertifySag(const FeModel& model, const Eigen::Vector3d& p, const Equilibrium& eq,
                         const Eigen::Vector3d& load, const Eigen::VectorXd& lo,
                         const Eigen::VectorXd& hi, Eigen::Vector3d* lambda) {
  const int N = model.num_cables(), n = model.elements_per_cable();
  Eigen::Matrix3Xd W(3, N);
  for (int i = 0; i < N; ++i) W.col(i) = (model.NodePosition(eq.x, i, n - 1) - eq.ee_position()).normalized();
  const Eigen::Vector3d w =
      load + (detail::EeNodeWeight(model, eq.L) - model.robot().ee_mass * model.gravity()) *
                 Eigen::Vector3d::UnitZ();
  const TensionDistribution d = DistributeTensions(W, w, lo, hi);
  *lambda = d.multiplier;
  IkCertificate cert = Certify(model, p, IkMethod::kSag, eq, W, w, eq.tension_ee_end, *lambda, lo, hi);
  cert.lower_bounds = lo;
  return cert;
}

}  // namespace

const char* IkMethodName(IkMethod method) { return method == IkMethod::kMassless ? "massless" : "sag"; }

bool IkMethodFromName(const std::string& name, IkMethod* out) {
  return EnumFromName(name, {IkMethod::kMassless, IkMethod::kSag}, &IkMethodName, out);
}

Equilibrium SolveInverseKinematics(const FeModel& model, const Eigen::Vector3d& p,
                                   const Eigen::Vector3d& acceleration, IkMethod method,
                                   const Equilibrium* warm_start) {
  return SolveInverseKinematicsCertified(model, p, acceleration, method, warm_start).equilibrium;
}

IkResult SolveInverseKinematicsCertified(const FeModel& model, const Eigen::Vector3d& p,
                                         const Eigen::Vector3d& acceleration, IkMethod method,
                                         const Equilibrium* warm_start) {
  if (!p.allFinite() || !acceleration.allFinite()) {
    throw InputError("inverse kinematics: expected a finite position and acceleration, got p = " +
                     FormatVector(p) + " m, a = " + FormatVector(acceleration) + " m/s^2");
  }
  const int N = model.num_cables();
  const double m = model.robot().ee_mass, g = model.gravity();
  // W·T = m·(a − g⃗), g⃗ = (0, 0, −g): the cables balance the EE's weight and d'Alembert force.
  const Eigen::Vector3d load = m * (acceleration + g * Eigen::Vector3d::UnitZ());
  Eigen::Matrix3Xd W(3, N);
  Eigen::VectorXd chord(N);
  for (int i = 0; i < N; ++i) {
    const Eigen::Vector3d d = model.anchor(i) - p;
    chord[i] = d.norm();
    if (!(chord[i] > 1e-9)) Unreachable(p, "it coincides with the anchor of cable " + std::to_string(i));
    W.col(i) = d / chord[i];
  }
  const Eigen::VectorXd lo = Eigen::VectorXd::Constant(N, model.robot().tension_min);
  const Eigen::VectorXd hi = Eigen::VectorXd::Constant(N, model.robot().tension_max);
  const TensionDistribution massless = DistributeTensions(W, load, lo, hi);
  EquilibriumOptions options;
  options.ee_force = -m * acceleration;
  const Eigen::VectorXd* initial_x =
      warm_start && warm_start->x.size() == model.num_dofs() ? &warm_start->x : nullptr;

  // Start: the massless solution (λ of its KKT point), or, when it is infeasible, the clamped
  // minimum-norm distribution, in case the sag directions admit tensions the chords do not.
  Eigen::Vector3d lambda0 = massless.multiplier;
  if (massless.status != TensionStatus::kOptimal) {
    if (method == IkMethod::kMassless) Unreachable(p, massless.message);
    lambda0 = (W * W.transpose()).completeOrthogonalDecomposition().solve(load);
  }
  Eigen::VectorXd T0(N), L0(N);
  for (int i = 0; i < N; ++i) {
    T0[i] = massless.status == TensionStatus::kOptimal ? massless.tensions[i]
                                                       : std::clamp(W.col(i).dot(lambda0), lo[i], hi[i]);
    L0[i] = chord[i] / (1.0 + T0[i] / model.axial_stiffness(i));
  }
  if (method == IkMethod::kMassless) {
    IkResult result;
    result.equilibrium = SolveEquilibrium(model, L0, options, initial_x);
    result.certificate = Certify(model, p, method, result.equilibrium, W, load, T0, lambda0, lo, hi);
    return result;
  }

  // 1. The frozen-direction fixed point (the first release's method), accepted only when its
  //    result is certified: every cable on its taut branch, the criterion's KKT conditions for
  //    the equilibrium's own directions, the EE at p.
  //    A result that raised a lower bound is kept only as the last resort: raising a cable's
  //    bound to its least tension is this method's trap (the cable may be a long loop below the
  //    EE while a taut configuration with lower tensions exists), so the KKT Newton goes first.
  std::optional<IkResult> fixed_point;
  if (massless.status == TensionStatus::kOptimal) {
    fixed_point = SagByFixedPoint(model, p, load, lo, hi, T0, L0, warm_start, options);
    if (fixed_point && fixed_point->certificate.raised_lower_bounds.empty()) return *fixed_point;
  }
  // 2. Otherwise the KKT Newton in the lengths (SagKktSolver).
  SagKktSolver solver(model, p, load);
  std::string failure;
  bool solved = false;
  int steps = 0;
  // 1. From the warm start (a neighbouring configuration), at the full weight.
  if (warm_start && warm_start->L.size() == N) {
    std::vector<CableState> c;
    if (solver.EvaluateAll(warm_start->L, 1.0, nullptr, &c)) {
      Eigen::Matrix3Xd Wc(3, N);
      for (int i = 0; i < N; ++i) Wc.col(i) = c[i].u;
      const TensionDistribution d = DistributeTensions(Wc, solver.Load(warm_start->L, 1.0), lo, hi);
      if (d.status == TensionStatus::kOptimal) {
        solver.L_ = warm_start->L;
        solver.lambda_ = d.multiplier;
        solver.cables_ = c;
        ++steps;
        solved = solver.Newton(1.0, &failure);
      }
    }
  }
  // 2. From the massless solution, at the full weight; 3. continuation in the weight.
  auto reset = [&] {
    solver.L_ = L0;
    solver.lambda_ = lambda0;
    solver.cables_.clear();
  };
  if (!solved && solver.infeasible_.empty()) {
    reset();
    ++steps;
    solved = solver.Newton(1.0, &failure);
  }
  double s_done = 0.0;
  if (!solved && solver.infeasible_.empty()) {
    reset();
    double ds = 0.25;
    while (s_done < 1.0 && ds >= 1e-4 && solver.infeasible_.empty()) {
      const double s_try = std::min(1.0, s_done + ds);
      const Eigen::VectorXd L_saved = solver.L_;
      const Eigen::Vector3d lambda_saved = solver.lambda_;
      const std::vector<CableState> cables_saved = solver.cables_;
      ++steps;
      if (solver.Newton(s_try, &failure)) {
        s_done = s_try;
        ds = std::min(2 * ds, 0.5);
      } else {
        solver.L_ = L_saved;
        solver.lambda_ = lambda_saved;
        solver.cables_ = cables_saved;
        ds *= 0.25;
      }
    }
    solved = s_done == 1.0;
  }
  const Eigen::Vector3d lambda_final = solver.lambda_;
  const Eigen::VectorXd lo_final = solver.lo_;
  if (!solved && fixed_point) return *fixed_point;
  if (!solved) {
    if (!solver.infeasible_.empty()) Unreachable(p, solver.infeasible_);
    // Why: the criterion for the directions where the continuation stopped.
    std::string why = massless.status != TensionStatus::kOptimal ? massless.message : "";
    if (s_done > 0 || why.empty()) {
      std::vector<CableState> c;
      if (solver.EvaluateAll(solver.L_, s_done, nullptr, &c)) {
        Eigen::Matrix3Xd Wc(3, N);
        for (int i = 0; i < N; ++i) Wc.col(i) = c[i].u;
        const TensionDistribution d =
            DistributeTensions(Wc, solver.Load(solver.L_, std::min(1.0, s_done + 1e-4)), solver.lo_, hi);
        if (d.status != TensionStatus::kOptimal) why = d.message;
      }
    }
    if (why.empty()) why = "the sag-compensated KKT Newton failed (" + failure + ")";
    Unreachable(p, why + " (continuation in the cable weight from the massless solution stopped at " +
                       FormatNumber(100 * s_done) + " % of the weight)");
  }

  const Eigen::VectorXd L = solver.L_;
  std::vector<CableChain> chains;
  for (const CableState& c : solver.cables_) chains.push_back(c.chain);
  const Eigen::VectorXd x = detail::StateFromChains(model, chains);
  IkResult result;
  result.equilibrium = SolveEquilibrium(model, L, options, &x);
  const Equilibrium& eq = result.equilibrium;
  const int n = model.elements_per_cable();
  Eigen::Matrix3Xd We(3, N);
  for (int i = 0; i < N; ++i) We.col(i) = (model.NodePosition(eq.x, i, n - 1) - eq.ee_position()).normalized();
  result.certificate = Certify(model, p, method, eq, We, solver.Load(L, 1.0), eq.tension_ee_end,
                               lambda_final, lo_final, hi);
  result.certificate.method = "sag-kkt-newton";
  for (int i = 0; i < N; ++i) {
    if (lo_final[i] > lo[i]) result.certificate.raised_lower_bounds.push_back(i);
  }
  if (!result.certificate.hanging_cables.empty()) {
    const int i = result.certificate.hanging_cables.front();
    Unreachable(p, "no taut-branch configuration found: the only one found has " + CableName(i) +
                       " hanging below the EE (L = " + FormatNumber(result.certificate.length_to_chord[i]) +
                       " × its chord, EE-end tension " + FormatNumber(eq.tension_ee_end[i]) + " N)");
  }
  result.certificate.newton_iterations = solver.iterations_;
  result.certificate.continuation_steps = steps;
  return result;
}

}  // namespace cdpm
