// The platform's static equilibrium under given lengths (platform_statics.h): Newton with a line
// search, then, where Newton from the given start fails, a continuation from that start.
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "cdpm/design/cable_chain.h"
#include "cdpm/design/cable_element.h"
#include "cdpm/design/platform_statics.h"
#include "cdpm/runtime/demand.h"
#include "cdpm/runtime/input_error.h"
#include "model_internal.h"
#include "platform_internal.h"

namespace cdpm {
namespace {

using detail::FormatNumber;
using detail::MomentScale;

// Every cable's interior nodes as its fixed-ends chain between the anchor and the attachment.
void ShapeCables(const PlatformModel& model, const Eigen::VectorXd& L, PlatformState* q) {
  const int n = model.elements_per_cable();
  if (n == 1) return;
  for (int i = 0; i < model.num_cables(); ++i) {
    const Eigen::Vector3d a = model.anchor(i), b = model.NodePosition(*q, i, n);
    const CableSpec spec{model.axial_stiffness(i), model.mass_per_length(i), n, model.gravity()};
    try {
      const CableChain chain = SolveCableChain(a, b, L[i], spec);
      for (int k = 1; k < n; ++k) q->nodes.segment<3>(model.NodeDof(i, k)) = chain.nodes.col(k);
    } catch (const InputError&) {
      for (int k = 1; k < n; ++k) q->nodes.segment<3>(model.NodeDof(i, k)) = a + (b - a) * double(k) / n;
    }
  }
}

// One Newton solve of F(q, L) − bias = 0 from *q (bias: nullptr for zero).
struct NewtonSolve {
  const PlatformModel& model;
  const Eigen::VectorXd& L;
  const PlatformWrench& external;
  const Eigen::VectorXd* bias = nullptr;
  double tolerance = 0.0;
  int max_iterations = 0;
  // Out: where it stopped.
  int iterations = 0;
  double residual = 0.0;
  std::string failure;  // empty when converged

  void Forces(const PlatformState& q, Eigen::VectorXd* F, Eigen::MatrixXd* K) const {
    ComputePlatformForces(model, q, L, F, K, external);
    if (bias) *F -= *bias;
  }

  bool Run(PlatformState* q) {
    constexpr int kMaxReshapes = 5;
    const bool neutral_rotation = MomentScale(model) == 0.0;
    Eigen::VectorXd F, F_trial;
    Eigen::MatrixXd K;
    int reshapes = 0;
    Forces(*q, &F, &K);
    residual = PlatformResidual(model, F);
    while (!(residual <= tolerance)) {
      if (iterations >= max_iterations) {
        failure = "no convergence after " + std::to_string(iterations) + " Newton iterations, residual " +
                  FormatNumber(residual) + " N (tolerance " + FormatNumber(tolerance) + " N)";
        return false;
      }
      ++iterations;
      // Every attachment at G (the point-mass limit): the rotation has no stiffness and no
      // coupling (K's θ rows and columns are exactly zero), any R is an equilibrium: keep it.
      if (neutral_rotation) K.block<3, 3>(model.platform_dof() + 3, model.platform_dof() + 3).setIdentity();
      const Eigen::PartialPivLU<Eigen::MatrixXd> lu(K);
      const bool singular = !(lu.rcond() > 1e-15);
      bool accepted = false;
      PlatformState trial;
      if (!singular) {
        const Eigen::VectorXd step = lu.solve(F);  // F(q ⊕ δ) ≈ F − K δ
        const double merit = F.norm();
        double t = 1.0;
        for (int halving = 0; halving < 40; ++halving, t *= 0.5) {
          trial = model.Retract(*q, t * step);
          Forces(trial, &F_trial, nullptr);
          if (F_trial.allFinite() && F_trial.norm() < (1.0 - 1e-4 * t) * merit) {
            accepted = true;
            break;
          }
        }
      }
      if (!accepted && reshapes < kMaxReshapes) {
        // A singular tangent (interior nodes between slack elements carry their weight and no
        // stiffness) or no decrease along Newton's step (a slack/taut kink on the way): re-shape
        // every cable as its chain between the anchor and the current attachment, as at the
        // start, and go on from there.
        ++reshapes;
        ShapeCables(model, L, q);
        Forces(*q, &F, &K);
        residual = PlatformResidual(model, F);
        continue;
      }
      if (!accepted) {
        failure = singular ? "singular tangent stiffness (reciprocal condition " + FormatNumber(lu.rcond()) +
                                 ") at residual " + FormatNumber(residual) + " N"
                           : "the line search found no decrease at residual " + FormatNumber(residual) +
                                 " N (tolerance " + FormatNumber(tolerance) + " N)";
        return false;
      }
      *q = std::move(trial);
      Forces(*q, &F, &K);
      residual = PlatformResidual(model, F);
    }
    return true;
  }
};

// The Newton homotopy H(q, λ) = F(q) − (1 − λ) F(q₀): the start q₀ solves λ = 0, λ = 1 is the
// equilibrium. λ advances in steps that double after a solved step and shrink by 4 after a
// failed one; the intermediate solves stop at 1e-6 of the start's residual (they only keep the
// path in Newton's basin), the last at the tolerance. Returns false (and why) where the step
// falls below 1e-6: the path meets a fold or a region of slack cables without stiffness.
bool ContinueFromStart(const PlatformModel& model, const Eigen::VectorXd& L, const PlatformWrench& external,
                       double tolerance, int max_iterations, PlatformState* q, int* iterations,
                       double* residual, std::string* failure) {
  Eigen::VectorXd F0;
  ComputePlatformForces(model, *q, L, &F0, nullptr, external);
  const double loose = std::max(tolerance, 1e-6 * PlatformResidual(model, F0));
  double lambda = 0.0, step = 0.25;
  Eigen::VectorXd bias;
  while (lambda < 1.0) {
    const double next = std::min(1.0, lambda + step);
    bias = (1.0 - next) * F0;
    NewtonSolve solve{model, L, external, &bias, next == 1.0 ? tolerance : loose, next == 1.0 ? max_iterations : 20, 0, 0.0, {}};
    PlatformState trial = *q;
    const bool ok = solve.Run(&trial);
    *iterations += solve.iterations;
    *residual = solve.residual;
    if (ok) {
      *q = std::move(trial);
      lambda = next;
      step = std::min(2.0 * step, 0.5);
      continue;
    }
    step *= 0.25;
    if (step < 1e-6) {
      *failure = "the continuation from the start stopped at lambda = " + FormatNumber(lambda) + " (" +
                 solve.failure + ")";
      return false;
    }
  }
  return true;
}

// The tolerance the residual must meet.
double EquilibriumTolerance(const PlatformModel& model, const Eigen::VectorXd& L,
                                    double force_tolerance) {
  // model.md §9: a residual cannot go below about ulp(L)·EA/l.
  double tolerance = force_tolerance;
  for (int i = 0; i < model.num_cables(); ++i) {
    const double ulp = std::nextafter(L[i], std::numeric_limits<double>::infinity()) - L[i];
    tolerance = std::max(tolerance, 16.0 * ulp * model.axial_stiffness(i) / model.ElementLength(L, i));
  }
  return tolerance;
}

}  // namespace

double PlatformResidual(const PlatformModel& model, const Eigen::VectorXd& force) {
  const int T = model.platform_dof() + 3;
  const double scale = std::max(1.0, MomentScale(model));
  return std::max(force.head(T).cwiseAbs().maxCoeff(), force.tail<3>().cwiseAbs().maxCoeff() / scale);
}

PlatformEquilibrium SolvePlatformEquilibrium(const PlatformModel& model, const Eigen::VectorXd& L,
                                             const PlatformState& initial,
                                             const PlatformEquilibriumOptions& options) {
  model.CheckLengths(L);
  CDPM_DEMAND(initial.nodes.size() == model.num_node_dofs());
  PlatformState q = initial;
  ShapeCables(model, L, &q);
  const PlatformState start = q;
  const double tolerance = EquilibriumTolerance(model, L, options.force_tolerance);
  NewtonSolve newton{model, L, options.external, nullptr, tolerance, options.max_iterations, 0, 0.0, {}};
  int iterations = 0;
  double residual = 0.0;
  if (newton.Run(&q)) {
    iterations = newton.iterations;
    residual = newton.residual;
  } else {
    // Newton from the start wandered off (a start far from the solution, where slack/taut kinks
    // stop the line search): follow the homotopy from the same start instead.
    q = start;
    iterations = newton.iterations;
    std::string why;
    if (!ContinueFromStart(model, L, options.external, tolerance, options.max_iterations, &q, &iterations,
                           &residual, &why)) {
      throw InputError("static equilibrium (platform): no equilibrium found from the start " +
                       detail::PoseText(start.position, start.rotation) + ": Newton: " + newton.failure +
                       "; " + why);
    }
  }
  const int n = model.elements_per_cable();
  for (int i = 0; i < model.num_cables(); ++i) {
    for (int k = 1; k <= n; ++k) {
      const CableElementForce s =
          EvaluateCableElementForce(model.NodePosition(q, i, k - 1), model.NodePosition(q, i, k),
                                    model.ElementLength(L, i), model.axial_stiffness(i));
      if (s.slack) {
        throw InputError("static equilibrium (platform): cable " + std::to_string(i) + " element " +
                         std::to_string(k) + " is slack at the solution (chord " +
                         FormatNumber(s.chord) + " m <= unstressed " +
                         FormatNumber(model.ElementLength(L, i)) + " m), residual " +
                         FormatNumber(residual) + " N");
      }
    }
  }
  PlatformEquilibrium eq;
  eq.state = std::move(q);
  eq.L = L;
  eq.tension_ee_end = PlatformEeEndTensions(model, eq.state, L);
  eq.tension_anchor_end = PlatformAnchorEndTensions(model, eq.state, L);
  eq.external = options.external;
  eq.iterations = iterations;
  eq.residual = residual;
  eq.tolerance = tolerance;
  return eq;
}

}  // namespace cdpm
