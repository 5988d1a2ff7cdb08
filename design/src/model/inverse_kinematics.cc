#include "cdpm/design/inverse_kinematics.h"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "cdpm/design/cable_chain.h"
#include "cdpm/design/tension_distribution.h"
#include "cdpm/runtime/input_error.h"
#include "model_internal.h"

namespace cdpm {
namespace {

using detail::FormatNumber;
using detail::FormatVector;

constexpr int kMaxFixedPointIterations = 100;
constexpr int kMaxLengthIterations = 60;

[[noreturn]] void Unreachable(const Eigen::Vector3d& p, const std::string& why) {
  throw InputError("inverse kinematics: p = " + FormatVector(p) + " m is unreachable: " + why);
}

Eigen::VectorXd Distribute(const FeModel& model, const Eigen::Vector3d& p, const Eigen::Matrix3Xd& W,
                           const Eigen::Vector3d& load) {
  const TensionDistribution d =
      DistributeTensions(W, load, model.robot().tension_min, model.robot().tension_max);
  if (d.status != TensionStatus::kOptimal) Unreachable(p, d.message);
  return d.tensions;
}

// The cable i from its anchor to p whose last element carries the tension `tension`: 1-D Newton
// on L (the taut branch, where the EE-end tension decreases with L), every step an exact chain.
CableChain ChainWithEeTension(const FeModel& model, int i, const Eigen::Vector3d& p, double tension,
                              double* L) {
  const CableSpec spec = detail::CableSpecOf(model, i);
  const Eigen::Vector3d anchor = model.anchor(i);
  CableChain chain = SolveCableChain(anchor, p, *L, spec);
  for (int it = 0;; ++it) {
    const Eigen::Vector3d tau = -chain.force_on_end;
    const double gap = tau.norm() - tension;
    if (std::abs(gap) <= 1e-12 * std::max(tension, 1.0)) return chain;
    const double slope = tau.normalized().dot(-chain.dforce_on_end_dlength);  // d|τ_n|/dL
    // The chain's tension carries round-off of (EA/L)·eps·|x|: stop when the step in L is at
    // the 1e-12 level (the EE then sits at p to far better than 1e-9 m).
    if (slope < 0 && std::abs(gap / slope) <= 1e-12 * *L) return chain;
    if (!(slope < 0) || it == kMaxLengthIterations) {
      Unreachable(p, "cable " + std::to_string(i) + " cannot reach it with an EE-end tension of " +
                         FormatNumber(tension) + " N (its own weight needs more; closest " +
                         FormatNumber(tau.norm()) + " N at L = " + FormatNumber(*L) + " m)");
    }
    double step = -gap / slope;
    // Keep L positive; halve steps that do not reduce the gap.
    for (int cut = 0;; ++cut) {
      const double trial_L = *L + step;
      if (trial_L > 0) {
        const Eigen::Vector3d guess = tau;
        CableChain trial = SolveCableChain(anchor, p, trial_L, spec, &guess);
        if (std::abs(trial.tension_ee_end() - tension) < std::abs(gap) ||
            std::abs(gap) < 1e-6 * tension || cut == 30) {
          *L = trial_L;
          chain = std::move(trial);
          break;
        }
      }
      step *= 0.5;
    }
  }
}

}  // namespace

const char* IkMethodName(IkMethod method) { return method == IkMethod::kMassless ? "massless" : "sag"; }

Equilibrium SolveInverseKinematics(const FeModel& model, const Eigen::Vector3d& p,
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
  Eigen::VectorXd T = Distribute(model, p, W, load);
  Eigen::VectorXd L(N);
  for (int i = 0; i < N; ++i) L[i] = chord[i] / (1.0 + T[i] / model.axial_stiffness(i));

  EquilibriumOptions options;
  options.ee_force = -m * acceleration;
  const Eigen::VectorXd* initial_x =
      warm_start && warm_start->x.size() == model.num_dofs() ? &warm_start->x : nullptr;
  if (method == IkMethod::kMassless) return SolveEquilibrium(model, L, options, initial_x);

  // Sag-compensated: fixed point T -> (chains with EE-end tensions T) -> directions of the last
  // elements at p -> minimum-norm tensions for those directions (with the EE node's share of the
  // cable weight added to the load).
  if (warm_start && warm_start->L.size() == N) L = warm_start->L;
  std::vector<CableChain> chains(N);
  for (int it = 0;; ++it) {
    for (int i = 0; i < N; ++i) {
      chains[i] = ChainWithEeTension(model, i, p, T[i], &L[i]);
      W.col(i) = chains[i].force_on_end.normalized();
    }
    const Eigen::Vector3d total_load = load + (detail::EeNodeWeight(model, L) - m * g) * Eigen::Vector3d::UnitZ();
    const Eigen::VectorXd next = Distribute(model, p, W, total_load);
    const double change = (next - T).cwiseAbs().maxCoeff();
    T = next;
    if (change <= 1e-10 * std::max(T.cwiseAbs().maxCoeff(), 1.0)) break;
    if (it == kMaxFixedPointIterations) {
      Unreachable(p, "the sag-compensated tensions did not converge (last change " +
                         FormatNumber(change) + " N)");
    }
  }
  for (int i = 0; i < N; ++i) chains[i] = ChainWithEeTension(model, i, p, T[i], &L[i]);
  const Eigen::VectorXd x = detail::StateFromChains(model, chains);
  return SolveEquilibrium(model, L, options, &x);
}

}  // namespace cdpm
