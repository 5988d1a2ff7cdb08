#pragma once
// The sag-compensated IK's KKT Newton in the cable lengths (docs/model.md §3), private to
// inverse_kinematics.cc, which drives it: warm start, full weight, continuation in the weight.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "cdpm/design/cable_chain.h"
#include "cdpm/design/fe_model.h"

namespace cdpm::detail {

// Cable i as an exact chain from its anchor to the EE held at p, with unstressed length L.
struct CableState {
  CableChain chain;
  Eigen::Vector3d f;   // force on the EE [N]
  Eigen::Vector3d df;  // ∂f/∂L [N/m]
  double T = 0.0;      // |f| [N]
  double slope = 0.0;  // ∂|f|/∂L [N/m]; < 0 before the fold
  Eigen::Vector3d u;   // f/|f|
  Eigen::Vector3d du;  // ∂u/∂L [1/m]
  // The anchor is above p and f points down: the cable's lowest point is below its EE end (its
  // last element descends from the EE), docs/model.md §3.
  bool below_end = false;
  // On the taut branch (docs/model.md §3): before the fold and not hanging below its EE end.
  // Along L the branch ends at the first of the two; with the anchor above p that is where the
  // EE-end force turns horizontal, before the fold.
  bool Taut() const { return slope < 0 && !below_end; }
};

// The chain from `anchor` to `p` with unstressed length L [m] (warm-started from *guess when not
// null) written to *out; false when there is no taut chain or its force is zero or not finite.
bool EvaluateCable(const Eigen::Vector3d& anchor, const Eigen::Vector3d& p, double L,
                   const CableSpec& spec, const CableState* guess, CableState* out);

// The KKT system of the sag-compensated IK (inverse_kinematics.h) at a cable-weight scale s:
// unknowns L (N) and λ (3); residual R_i = |f_i| − clamp(u_iᵀλ, lo_i, hi_i), R_eq = Σ f_i − w(L).
// The driver sets the start (L_, lambda_, cables_) and reads the result from the same members.
class SagKktSolver {
 public:
  SagKktSolver(const FeModel& model, const Eigen::Vector3d& p, const Eigen::Vector3d& load);

  CableSpec Spec(int i, double s) const;

  // Load with the EE node's share of the cables' weight at scale s, w(L) [N].
  Eigen::Vector3d Load(const Eigen::VectorXd& L, double s) const;

  bool EvaluateAll(const Eigen::VectorXd& L, double s, const std::vector<CableState>* guess,
                   std::vector<CableState>* out) const;

  Eigen::VectorXd Residual(const std::vector<CableState>& c, const Eigen::VectorXd& L,
                           const Eigen::Vector3d& lambda, double s) const;

  // Whether cable state c is on the branch solved for: CableState::Taut with taut_branch_, else
  // before its fold (slope < 0).
  bool OnBranch(const CableState& c) const { return taut_branch_ ? c.Taut() : c.slope < 0; }

  // The end of cable i's branch (OnBranch) between L_taut (on it) and L_beyond (off it, or no taut
  // chain), by bisection in L; returns the least EE-end tension on the branch.
  double LeastTension(int i, double s, double L_taut, double L_beyond, const CableState& at_taut) const;

  // Searches forward in L from the state c_i for the end of cable i's branch (OnBranch); true with
  // its least EE-end tension at p there when found within 10 chords.
  bool FindFold(int i, double s, const CableState& c_i, double* least) const;

  // Cable i's least EE-end tension at p on its taut branch at weight scale s: searched forward in
  // L from the taut length L_start (doubling steps, at most 10 chords), then bisected. False when
  // no end is found (the branch reaches 10 chords, or the cable is not taut at L_start).
  bool LeastTautTension(int i, double s, double L_start, double* least) const;

  // The criterion's lower bounds at weight scale s (docs/model.md §3): T_min, raised for a cable
  // whose weight does not allow T_min on its taut branch at p to (1 + 1e-4) × its least
  // taut-branch EE-end tension. Fixed before the Newton, so the Newton's problem does not change
  // under it. Sets infeasible_ (and returns false) when a raised bound exceeds T_max.
  bool SetTautBranchBounds(double s, const Eigen::VectorXd& L_start);

  // Cable i's length on its taut branch whose EE-end tension is `tension` at weight scale s (1-D
  // bisection, T decreasing in L along the branch); false when the branch does not reach it.
  bool LengthAtTension(int i, double s, double tension, double* L) const;

  // With the full weight and the taut-branch bounds lo_ (SetTautBranchBounds(1, ...)): a proof
  // that no lengths keep every cable on its taut branch with its EE-end tension in [lo_, hi_] and
  // balance the load. The residual Σ f_i(L_i) − w(L) is separable (w's cable share is linear in
  // each L_i), so a direction y with Σ_i min_{L_i} y·(f_i − ∂w/∂L_i L_i) > y·w(0) excludes every
  // configuration: y searched over 2000 directions, each cable's minimum over 400 samples of its
  // admissible lengths refined by golden section. Returns the reason ("" when no such y is
  // found: the point may still have a taut-branch configuration).
  // *y, *margin: the direction and its margin [N] when found.
  std::string TautBranchInfeasibility(Eigen::Vector3d* y, double* margin) const;

  // The force residual that round-off alone leaves in the chains: positions carry eps·|x|
  // errors, multiplied by the largest element stiffness EA/l (as static_equilibrium.cc).
  double RoundoffFloor() const;

  // Active-set loop at scale s from (L_, lambda_) with the bounds lo_ (SetTautBranchBounds): for
  // a fixed active set the KKT system is smooth (InnerNewton); then the sign conditions of the
  // QP's KKT point are checked and the set updated, as the tension distribution does. The active
  // set is carried over from the previous call (the continuation's last step). True on
  // convergence.
  bool Newton(double s, std::string* failure);

  // Newton with a line search on the smooth KKT system of the current active set; steps that
  // take a cable off its taut branch are cut.
  bool InnerNewton(double s, std::string* failure);

  const FeModel& model_;
  Eigen::Vector3d p_, load_;
  int N_;
  // true: the taut branch (CableState::Taut), its bounds fixed before the Newton
  // (SetTautBranchBounds). false: the first sag release's branch, before each cable's fold, with a
  // bound raised to a fold the Newton runs into (raised_at_: the weight scale of the last raise);
  // kept for points without any taut-branch configuration (docs/model.md §3).
  bool taut_branch_ = true;
  Eigen::VectorXd tension_min_, lo_, hi_;
  std::vector<double> raised_at_;
  Eigen::VectorXd L_;
  Eigen::Vector3d lambda_ = Eigen::Vector3d::Zero();
  std::vector<CableState> cables_;
  Eigen::VectorXi active_;  // N: −1 at lo, +1 at hi, 0 free
  std::vector<int> changed_;  // N: active-set changes of cable i in stalls of this Newton call
  int iterations_ = 0;
  std::string infeasible_;  // set when a cable's least tension exceeds T_max
};

}  // namespace cdpm::detail
