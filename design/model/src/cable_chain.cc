#include "cdpm/design/cable_chain.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "cdpm/design/cable_element.h"
#include "cdpm/runtime/demand.h"
#include "cdpm/runtime/input_error.h"

namespace cdpm {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr int kMaxIterations = 200;

std::string Num(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}

// The exact chain for a given end tension τ_n and element length l (cable_chain.h).
struct ChainEvaluation {
  Eigen::Vector3d end;        // E(τ_n) [m]
  Eigen::Matrix3d flexibility;  // ∂E/∂τ_n, SPD [m/N]
  double potential = 0.0;     // Φ(τ_n) without the linear term [J]
  bool regular = true;        // no element has zero tension
};

class ChainShooter {
 public:
  ChainShooter(const Eigen::Vector3d& anchor, double l, const CableSpec& spec)
      : anchor_(anchor), l_(l), spec_(spec), node_weight_(spec.mass_per_length * l * spec.gravity) {}

  // τ_k = τ_n − (n−k)·w·ẑ, k = 1..n.
  Eigen::Vector3d ElementTension(const Eigen::Vector3d& tau_n, int k) const {
    Eigen::Vector3d t = tau_n;
    t.z() -= (spec_.elements - k) * node_weight_;
    return t;
  }

  ChainEvaluation Evaluate(const Eigen::Vector3d& tau_n, bool with_flexibility) const {
    ChainEvaluation ev;
    ev.end = anchor_;
    ev.flexibility.setZero();
    const double ea = spec_.axial_stiffness;
    for (int k = 1; k <= spec_.elements; ++k) {
      const Eigen::Vector3d t = ElementTension(tau_n, k);
      const double T = t.norm();
      if (!(T > 0)) {
        ev.regular = false;
        return ev;
      }
      const Eigen::Vector3d e = t / T;
      ev.end += l_ * (e + t / ea);
      ev.potential += l_ * (T + 0.5 * T * T / ea);
      if (with_flexibility) {
        ev.flexibility += (l_ / T) * (Eigen::Matrix3d::Identity() - e * e.transpose());
        ev.flexibility.diagonal().array() += l_ / ea;
      }
    }
    return ev;
  }

  // |B − E| when element k carries no tension (it is skipped; the others are taut) [m].
  double GapWithoutElement(const Eigen::Vector3d& tau_n, int skipped, const Eigen::Vector3d& end) const {
    Eigen::Vector3d e_sum = anchor_;
    for (int k = 1; k <= spec_.elements; ++k) {
      if (k == skipped) continue;
      const Eigen::Vector3d t = ElementTension(tau_n, k);
      const double T = t.norm();
      if (!(T > 0)) return std::numeric_limits<double>::infinity();
      e_sum += l_ * (t / T + t / spec_.axial_stiffness);
    }
    return (end - e_sum).norm();
  }

  // ∂E/∂l at fixed τ_n (the factor l and the node weights ρ·l·g).
  Eigen::Vector3d EndDerivativeWrtElementLength(const Eigen::Vector3d& tau_n) const {
    const double ea = spec_.axial_stiffness;
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    for (int k = 1; k <= spec_.elements; ++k) {
      const Eigen::Vector3d t = ElementTension(tau_n, k);
      const double T = t.norm();
      const Eigen::Vector3d e = t / T;
      d += e + t / ea;
      const Eigen::Vector3d dt(0, 0, -(spec_.elements - k) * spec_.mass_per_length * spec_.gravity);
      d += l_ * ((dt - e * e.dot(dt)) / T + dt / ea);
    }
    return d;
  }

 private:
  Eigen::Vector3d anchor_;
  double l_;
  CableSpec spec_;
  double node_weight_;
};

}  // namespace

CableChain SolveCableChain(const Eigen::Vector3d& anchor, const Eigen::Vector3d& end, double L,
                           const CableSpec& spec, const Eigen::Vector3d* tension_guess) {
  CDPM_DEMAND(spec.elements >= 1 && spec.axial_stiffness > 0 && spec.mass_per_length >= 0);
  if (!(std::isfinite(L) && L > 0)) {
    throw InputError("expected a positive unstressed length, got " + Num(L));
  }
  const int n = spec.elements;
  const double l = L / n;
  const Eigen::Vector3d chord_vector = end - anchor;
  const double chord = chord_vector.norm();
  const double weight = spec.mass_per_length * L * spec.gravity;
  if (weight == 0 && chord <= L) {
    throw InputError("weightless and unstressed length " + Num(L) + " m >= chord " + Num(chord) +
                     " m: slack, no taut equilibrium");
  }
  const ChainShooter shooter(anchor, l, spec);

  Eigen::Vector3d tau;
  if (tension_guess) {
    tau = *tension_guess;
  } else {
    // Straight-chord tension (at least the cable's weight) along the chord, and the vertical
    // component of a symmetric sag.
    const Eigen::Vector3d e = chord > 0 ? Eigen::Vector3d(chord_vector / chord) : Eigen::Vector3d::UnitZ();
    const double T0 = std::max(spec.axial_stiffness * (chord - L) / L, weight);
    tau = T0 * e;
    tau.z() += 0.5 * (n - 1) * spec.mass_per_length * l * spec.gravity;
  }

  // Newton on min Φ(τ) − (B − A)·τ (strictly convex), Armijo backtracking.
  const double scale = anchor.cwiseAbs().maxCoeff() + end.cwiseAbs().maxCoeff() + L;
  auto objective = [&](const ChainEvaluation& ev, const Eigen::Vector3d& t) {
    return ev.potential - chord_vector.dot(t);
  };
  ChainEvaluation ev = shooter.Evaluate(tau, true);
  if (!ev.regular) {
    tau.x() += 1e-3 * (weight + 1.0);
    ev = shooter.Evaluate(tau, true);
  }
  CDPM_DEMAND(ev.regular);
  int iteration = 0;
  for (;; ++iteration) {
    const Eigen::Vector3d gap = ev.end - end;  // ∇Φ
    if (gap.cwiseAbs().maxCoeff() <= 16 * kEps * scale) break;
    if (iteration == kMaxIterations) break;
    const Eigen::Vector3d step = -ev.flexibility.ldlt().solve(gap);
    const double f0 = objective(ev, tau), slope = gap.dot(step);
    double alpha = 1.0;
    ChainEvaluation trial;
    for (int cut = 0;; ++cut) {
      trial = shooter.Evaluate(tau + alpha * step, true);
      // Armijo on Φ, or a smaller gradient: near the solution Φ's decrease is below its round-off.
      if (trial.regular && (objective(trial, tau + alpha * step) <= f0 + 1e-4 * alpha * slope ||
                            (trial.end - end).norm() < 0.5 * gap.norm())) {
        break;
      }
      if (cut == 60) break;
      alpha *= 0.5;
    }
    if (!trial.regular) break;
    const bool stalled = (alpha * step).cwiseAbs().maxCoeff() <= 4 * kEps * tau.cwiseAbs().maxCoeff();
    tau += alpha * step;
    ev = trial;
    if (stalled) break;
  }
  // Converged (or stalled at round-off: a gap of a few ulps of the geometry is accepted).
  const double gap = (ev.end - end).norm();
  if (!(gap <= 1e-10 * scale)) {
    // The usual cause: the minimiser sits on the kink τ_k = 0 of Φ, i.e. element k is slack at
    // the equilibrium (a very long cable hanging in a loop with few elements). Exact test: with
    // τ_k = 0 (τ_n = (n−k)·w·ẑ) the other elements end within reach l of each other.
    for (int k = 1; k <= n; ++k) {
      const Eigen::Vector3d kink = (n - k) * spec.mass_per_length * l * spec.gravity * Eigen::Vector3d::UnitZ();
      if (shooter.GapWithoutElement(kink, k, end) <= l) {
        throw InputError("element " + std::to_string(k) + " of " + std::to_string(n) +
                         " is slack at the equilibrium (zero tension; the cable hangs in a loop)");
      }
    }
    throw InputError("the chain equilibrium did not converge in " + std::to_string(iteration) +
                     " iterations (end point gap " + Num(gap) + " m)");
  }

  CableChain chain;
  chain.iterations = iteration;
  chain.nodes.resize(3, n + 1);
  chain.element_tension.resize(3, n);
  chain.nodes.col(0) = anchor;
  for (int k = 1; k <= n; ++k) {
    const Eigen::Vector3d t = shooter.ElementTension(tau, k);
    chain.element_tension.col(k - 1) = t;
    chain.nodes.col(k) = chain.nodes.col(k - 1) + l * (t / t.norm() + t / spec.axial_stiffness);
  }
  chain.nodes.col(n) = end;  // equal to the shot end to round-off
  chain.force_on_end = -tau;
  chain.force_on_anchor = chain.element_tension.col(0);
  const Eigen::Matrix3d stiffness = ev.flexibility.inverse();
  chain.end_stiffness = 0.5 * (stiffness + stiffness.transpose());
  chain.dforce_on_end_dlength = stiffness * shooter.EndDerivativeWrtElementLength(tau) / n;
  return chain;
}

namespace {
// Visits the elements of a fixed-ends chain: visit(k, index_a, index_b, state), index −1 = fixed.
template <typename Visit>
void ForEachChainElement(const Eigen::Matrix3Xd& nodes, double L, const CableSpec& spec,
                         Visit&& visit) {
  const int n = spec.elements;
  CDPM_DEMAND(nodes.cols() == n + 1);
  for (int k = 1; k <= n; ++k) {
    const int a = k - 1 >= 1 ? 3 * (k - 2) : -1;
    const int b = k <= n - 1 ? 3 * (k - 1) : -1;
    visit(a, b, EvaluateCableElement(nodes.col(k - 1), nodes.col(k), L / n, spec.axial_stiffness));
  }
}
}  // namespace

Eigen::MatrixXd CableChainInteriorStiffness(const Eigen::Matrix3Xd& nodes, double L,
                                            const CableSpec& spec) {
  const int size = 3 * (spec.elements - 1);
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(size, size);
  ForEachChainElement(nodes, L, spec, [&](int a, int b, const CableElementState& s) {
    if (a >= 0) K.block<3, 3>(a, a) += s.stiffness;
    if (b >= 0) K.block<3, 3>(b, b) += s.stiffness;
    if (a >= 0 && b >= 0) {
      K.block<3, 3>(a, b) -= s.stiffness;
      K.block<3, 3>(b, a) -= s.stiffness;
    }
  });
  return K;
}

Eigen::VectorXd CableChainInteriorForces(const Eigen::Matrix3Xd& nodes, double L,
                                         const CableSpec& spec) {
  const int size = 3 * (spec.elements - 1);
  Eigen::VectorXd F = Eigen::VectorXd::Zero(size);
  for (int j = 2; j < size; j += 3) F[j] = -spec.mass_per_length * (L / spec.elements) * spec.gravity;
  ForEachChainElement(nodes, L, spec, [&](int a, int b, const CableElementState& s) {
    if (a >= 0) F.segment<3>(a) += s.tension * s.direction;
    if (b >= 0) F.segment<3>(b) -= s.tension * s.direction;
  });
  return F;
}

Eigen::MatrixXd CableChainInteriorMass(double L, const CableSpec& spec, MassModel mass_model) {
  const int n = spec.elements, size = 3 * (n - 1);
  const double element_mass = spec.mass_per_length * L / n;
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(size, size);
  if (mass_model == MassModel::kLumped) {
    M.diagonal().setConstant(element_mass);
    return M;
  }
  M.diagonal().setConstant(4.0 * element_mass / 6.0);
  for (int k = 0; k + 3 < size; ++k) {
    M(k, k + 3) = M(k + 3, k) = element_mass / 6.0;
  }
  return M;
}

}  // namespace cdpm
