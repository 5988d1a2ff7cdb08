// The IK driver (inverse_kinematics.h): the massless solution, then for sag the stages in turn:
// the frozen-direction fixed point (sag_fixed_point.h), the KKT Newton (sag_kkt_solver.h) from the
// warm start, the massless solution and a continuation in the weight; each result certified
// (ik_certificate.h).
#include "cdpm/design/inverse_kinematics.h"

#include <Eigen/Dense>
#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include "cdpm/design/cable_chain.h"
#include "cdpm/design/enum_names.h"
#include "cdpm/design/tension_distribution.h"
#include "cdpm/runtime/input_error.h"
#include "ik_certificate.h"
#include "model_internal.h"
#include "sag_fixed_point.h"
#include "sag_kkt_solver.h"

namespace cdpm {

using detail::CableName;
using detail::CableState;
using detail::Certify;
using detail::FormatNumber;
using detail::FormatVector;
using detail::SagByFixedPoint;
using detail::SagKktSolver;
using detail::Unreachable;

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
