#include "cdpm/design/static_equilibrium.h"

#include <Eigen/Cholesky>
#include <Eigen/SparseCholesky>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "cdpm/design/cable_chain.h"
#include "cdpm/design/cable_element.h"
#include "cdpm/design/fe_forces.h"
#include "cdpm/runtime/demand.h"
#include "cdpm/runtime/input_error.h"
#include "model_internal.h"

namespace cdpm {
namespace {

using detail::FormatNumber;
using detail::FormatVector;
constexpr double kEps = std::numeric_limits<double>::epsilon();

// FE residual with the external EE force, ndof [N].
Eigen::VectorXd Residual(const FeModel& model, const Eigen::VectorXd& x, const Eigen::VectorXd& L,
                         const Eigen::Vector3d& ee_force, Eigen::SparseMatrix<double>* K = nullptr) {
  Eigen::VectorXd F;
  ComputeForcesSparse(model, x, L, &F, K);
  F.tail<3>() += ee_force;
  return F;
}

double TotalPotential(const FeModel& model, const Eigen::VectorXd& x, const Eigen::VectorXd& L,
                      const Eigen::Vector3d& ee_force) {
  return ElasticEnergy(model, x, L) + GravityEnergy(model, x, L) - ee_force.dot(x.tail<3>());
}

// The residual that round-off alone leaves: positions carry eps·|x| errors, multiplied by the
// largest element stiffness EA/l.
double RoundoffFloor(const FeModel& model, const Eigen::VectorXd& x, const Eigen::VectorXd& L) {
  double scale = x.cwiseAbs().maxCoeff(), stiffness = 0.0;
  for (int i = 0; i < model.num_cables(); ++i) {
    scale = std::max(scale, model.anchor(i).cwiseAbs().maxCoeff());
    stiffness = std::max(stiffness, model.axial_stiffness(i) / model.ElementLength(L, i));
  }
  return 64 * kEps * stiffness * std::max(scale, 1.0);
}

std::string DofName(const FeModel& model, int dof) {
  if (dof >= model.ee_dof()) return "the EE";
  const int n = model.elements_per_cable(), node = dof / 3;
  const int cable = node / (n - 1), k = node % (n - 1) + 1;
  return "cable " + std::to_string(cable) + " node " + std::to_string(k) + " (elements " +
         std::to_string(k) + " and " + std::to_string(k + 1) + ")";
}

[[noreturn]] void Fail(const FeModel& model, const std::string& what, const Eigen::VectorXd& F) {
  int worst = 0;
  const double residual = F.cwiseAbs().maxCoeff(&worst);
  throw InputError("static equilibrium: " + what + "; largest residual " + FormatNumber(residual) +
                   " N at " + DofName(model, worst));
}

// Full Newton on the sparse FE system from *x; true when the residual reached `tolerance`.
bool FullNewton(const FeModel& model, const Eigen::VectorXd& L, const EquilibriumOptions& options,
                int max_iterations, Eigen::VectorXd* x, int* iterations, std::string* failure) {
  Eigen::SparseMatrix<double> K;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;
  bool analysed = false;
  double previous = std::numeric_limits<double>::infinity();
  for (int it = 0;; ++it) {
    const Eigen::VectorXd F = Residual(model, *x, L, options.ee_force, &K);
    const double residual = F.cwiseAbs().maxCoeff();
    if (residual <= options.force_tolerance) return true;
    // Below the round-off floor, Newton steps stop paying once the residual stops decreasing.
    if (!(residual < 0.5 * previous) && residual <= RoundoffFloor(model, *x, L)) return true;
    previous = residual;
    if (it == max_iterations) {
      *failure = "no convergence in " + std::to_string(max_iterations) + " Newton iterations";
      return false;
    }
    if (!analysed) ldlt.analyzePattern(K), analysed = true;
    ldlt.factorize(K);
    if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 0)) {
      *failure = "singular or indefinite tangent stiffness (a slack element?)";
      return false;
    }
    const Eigen::VectorXd dx = ldlt.solve(F);  // K dx = F
    // Accept the full step when it reduces the residual, else backtrack on the potential.
    const double e0 = TotalPotential(model, *x, L, options.ee_force), slope = -F.dot(dx);
    double alpha = 1.0;
    Eigen::VectorXd trial = *x + dx;
    if (!(Residual(model, trial, L, options.ee_force).norm() < F.norm())) {
      for (int cut = 0; cut < 40; ++cut) {
        trial = *x + alpha * dx;
        if (TotalPotential(model, trial, L, options.ee_force) <= e0 + 1e-4 * alpha * slope) break;
        alpha *= 0.5;
      }
    }
    *x = trial;
    ++*iterations;
  }
}

// Every cable solved as a fixed-ends chain for an EE position p: the condensed problem.
struct Condensed {
  std::vector<CableChain> chains;
  Eigen::Vector3d force;      // net force on the EE [N]
  Eigen::Matrix3d stiffness;  // −∂force/∂p [N/m], SPD
  double potential = 0.0;     // total potential energy at the chains' equilibria [J]
};

Condensed EvaluateCondensed(const FeModel& model, const Eigen::VectorXd& L, const Eigen::Vector3d& p,
                            const Eigen::Vector3d& ee_force, const Condensed* previous) {
  Condensed c;
  const double ee_weight = detail::EeNodeWeight(model, L);
  c.force = ee_force - ee_weight * Eigen::Vector3d::UnitZ();
  c.stiffness.setZero();
  c.potential = ee_weight * p.z() - ee_force.dot(p);
  const int n = model.elements_per_cable();
  for (int i = 0; i < model.num_cables(); ++i) {
    const CableSpec spec = detail::CableSpecOf(model, i);
    const double l = model.ElementLength(L, i);
    if (spec.mass_per_length * spec.gravity == 0 && (p - model.anchor(i)).norm() <= L[i]) {
      // A weightless (single-element) cable longer than its chord: slack, no force.
      CableChain slack;
      slack.nodes.resize(3, n + 1);
      slack.nodes.col(0) = model.anchor(i);
      slack.nodes.col(n) = p;
      slack.element_tension.setZero(3, n);
      slack.force_on_end.setZero();
      slack.force_on_anchor.setZero();
      slack.end_stiffness.setZero();
      slack.dforce_on_end_dlength.setZero();
      c.chains.push_back(slack);
      continue;
    }
    Eigen::Vector3d guess;
    if (previous) guess = -previous->chains[i].force_on_end;
    const bool warm = previous && guess.norm() > 0;
    try {
      c.chains.push_back(SolveCableChain(model.anchor(i), p, L[i], spec, warm ? &guess : nullptr));
    } catch (const InputError& e) {
      throw InputError("static equilibrium: cable " + std::to_string(i) + " (EE at " +
                       FormatVector(p) + " m): " + e.what());
    }
    const CableChain& chain = c.chains.back();
    c.force += chain.force_on_end;
    c.stiffness += chain.end_stiffness;
    for (int k = 0; k < n; ++k) {
      c.potential += 0.5 * l * chain.element_tension.col(k).squaredNorm() / spec.axial_stiffness;
      if (k > 0) c.potential += spec.mass_per_length * l * spec.gravity * chain.nodes(2, k);
    }
  }
  return c;
}

// A start for the EE: below the anchors' centroid by the depth at which the shortest cable
// reaches the mean horizontal distance.
Eigen::Vector3d InitialEePosition(const FeModel& model, const Eigen::VectorXd& L) {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (int i = 0; i < model.num_cables(); ++i) centroid += model.anchor(i);
  centroid /= model.num_cables();
  double reach = 0.0, length = L.minCoeff();
  for (int i = 0; i < model.num_cables(); ++i) {
    reach += (model.anchor(i) - centroid).head<2>().norm() / model.num_cables();
  }
  centroid.z() -= std::sqrt(std::max(length * length - reach * reach, 0.0)) + 1e-3 * length;
  return centroid;
}

// Newton with a line search on the condensed potential of the EE position (convex: its Hessian
// Σ end_stiffness is SPD), every cable solved exactly as a chain.
Eigen::VectorXd SolveCondensed(const FeModel& model, const Eigen::VectorXd& L,
                               const EquilibriumOptions& options, int* iterations) {
  Eigen::Vector3d p = InitialEePosition(model, L);
  Condensed c = EvaluateCondensed(model, L, p, options.ee_force, nullptr);
  for (int it = 0;; ++it) {
    if (c.force.cwiseAbs().maxCoeff() <= 0.1 * options.force_tolerance) break;
    if (it == options.max_iterations) {
      Eigen::VectorXd F = Eigen::VectorXd::Zero(model.num_dofs());
      F.tail<3>() = c.force;
      Fail(model, "no convergence of the EE position in " + std::to_string(it) +
                      " iterations (at " + FormatVector(p) + " m)", F);
    }
    Eigen::LDLT<Eigen::Matrix3d> ldlt(c.stiffness);
    if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 0)) {
      Eigen::VectorXd F = Eigen::VectorXd::Zero(model.num_dofs());
      F.tail<3>() = c.force;
      Fail(model, "singular stiffness at the EE " + FormatVector(p) +
                      " m (fewer than 3 taut cables hold it)", F);
    }
    const Eigen::Vector3d dp = ldlt.solve(c.force);
    const double slope = -c.force.dot(dp);
    double alpha = 1.0;
    Condensed trial;
    for (int cut = 0;; ++cut) {
      // A trial EE position where some cable has no taut equilibrium (a slack element) is
      // rejected like one that does not decrease the potential.
      bool taut = true;
      try {
        trial = EvaluateCondensed(model, L, p + alpha * dp, options.ee_force, &c);
      } catch (const InputError&) {
        if (cut == 40) throw;
        taut = false;
      }
      if (taut && (trial.potential <= c.potential + 1e-4 * alpha * slope ||
                   trial.force.norm() < c.force.norm() || cut == 40)) {
        break;
      }
      alpha *= 0.5;
    }
    // Steps at the 1e-12 level: the chains' round-off (the FE polish finishes the job).
    const bool stalled = (alpha * dp).cwiseAbs().maxCoeff() <= 1e-12 * (p.cwiseAbs().maxCoeff() + 1);
    p += alpha * dp;
    c = std::move(trial);
    ++*iterations;
    if (stalled) break;
  }
  return detail::StateFromChains(model, c.chains);
}

void RequireTautElements(const FeModel& model, const Eigen::VectorXd& x, const Eigen::VectorXd& L,
                         const Eigen::VectorXd& F) {
  const int n = model.elements_per_cable();
  for (int i = 0; i < model.num_cables(); ++i) {
    const double l = model.ElementLength(L, i);
    for (int k = 1; k <= n; ++k) {
      const CableElementState s = EvaluateCableElement(
          model.NodePosition(x, i, k - 1), model.NodePosition(x, i, k), l, model.axial_stiffness(i));
      if (s.slack) {
        throw InputError("static equilibrium: cable " + std::to_string(i) + " element " +
                         std::to_string(k) + " is slack (chord " + FormatNumber(s.chord) +
                         " m <= unstressed length " + FormatNumber(l) + " m); residual " +
                         FormatNumber(F.cwiseAbs().maxCoeff()) + " N");
      }
    }
  }
}

}  // namespace

Equilibrium SolveEquilibrium(const FeModel& model, const Eigen::VectorXd& L,
                             const EquilibriumOptions& options, const Eigen::VectorXd* initial_x) {
  model.CheckLengths(L);
  if (!(options.force_tolerance > 0) || options.max_iterations < 1 || !options.ee_force.allFinite()) {
    throw InputError("equilibrium options: expected force_tolerance > 0, max_iterations >= 1 and a "
                     "finite ee_force");
  }
  Equilibrium eq;
  eq.L = L;
  eq.ee_force = options.ee_force;
  std::string failure;
  bool done = false;
  if (initial_x) {
    CDPM_DEMAND(initial_x->size() == model.num_dofs());
    eq.x = *initial_x;
    done = FullNewton(model, L, options, options.max_iterations, &eq.x, &eq.iterations, &failure);
  }
  if (!done) {
    eq.x = SolveCondensed(model, L, options, &eq.iterations);
    // Polish on the FE residual itself (the chains leave round-off only).
    if (!FullNewton(model, L, options, 5, &eq.x, &eq.iterations, &failure)) {
      Fail(model, failure, Residual(model, eq.x, L, options.ee_force));
    }
  }
  const Eigen::VectorXd F = Residual(model, eq.x, L, options.ee_force);
  eq.residual = F.cwiseAbs().maxCoeff();
  RequireTautElements(model, eq.x, L, F);
  eq.tension_ee_end = EeEndTensions(model, eq.x, L);
  eq.tension_anchor_end = AnchorEndTensions(model, eq.x, L);
  return eq;
}

}  // namespace cdpm
