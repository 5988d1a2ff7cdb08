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
  double slope = 0.0;  // ∂|f|/∂L [N/m]; < 0 on the taut branch
  Eigen::Vector3d u;   // f/|f|
  Eigen::Vector3d du;  // ∂u/∂L [1/m]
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

  // The cable's fold (least EE-end tension at p) between L_taut (slope < 0) and L_beyond (slope
  // >= 0 or no taut chain), by bisection on the sign of the slope; returns the least tension.
  double LeastTension(int i, double s, double L_taut, double L_beyond, const CableState& at_taut) const;

  // Searches forward in L from the taut state c_i for cable i's fold; true with its least
  // EE-end tension at p when found within 10 chords.
  bool FindFold(int i, double s, const CableState& c_i, double* least) const;

  // The force residual that round-off alone leaves in the chains: positions carry eps·|x|
  // errors, multiplied by the largest element stiffness EA/l (as static_equilibrium.cc).
  double RoundoffFloor() const;

  // Active-set loop at scale s from (L_, lambda_): for a fixed active set the KKT system is
  // smooth (InnerNewton); then the sign conditions of the QP's KKT point are checked and the set
  // updated, as the tension distribution does. True on convergence.
  bool Newton(double s, std::string* failure);

  // Newton with a line search on the smooth KKT system of the current active set.
  bool InnerNewton(double s, std::string* failure);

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

}  // namespace cdpm::detail
