// One cable between two fixed points: closed-form physics no one here wrote.
#include "cdpm/design/cable_chain.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <cstdio>
#include <vector>

#include "model_test_util.h"

namespace cdpm {
namespace {

using testing::CentralDifferences;
using testing::MatricesNear;

// Natural circular frequencies of the chain's interior nodes, restricted to the coordinates
// `axis` (0 x, 1 y, 2 z) when axis >= 0 (exact when those coordinates decouple), ascending.
Eigen::VectorXd ChainOmegas(const CableChain& chain, double L, const CableSpec& spec, MassModel mass,
                            int axis) {
  Eigen::MatrixXd K = CableChainInteriorStiffness(chain.nodes, L, spec);
  Eigen::MatrixXd M = CableChainInteriorMass(L, spec, mass);
  if (axis >= 0) {
    const int m = spec.elements - 1;
    Eigen::MatrixXd Ks(m, m), Ms(m, m);
    for (int r = 0; r < m; ++r)
      for (int c = 0; c < m; ++c) Ks(r, c) = K(3 * r + axis, 3 * c + axis), Ms(r, c) = M(3 * r + axis, 3 * c + axis);
    K = Ks, M = Ms;
  }
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> solver(K, M, Eigen::EigenvaluesOnly);
  return solver.eigenvalues().cwiseSqrt();
}

// A horizontal pre-tensioned string, no gravity: span 10 m, T ≈ 100 N.
struct TautString {
  CableSpec spec;
  double L = 0.0, span = 10.0;
  CableChain chain;
  double tension = 0.0;
  explicit TautString(int n) {
    spec = CableSpec{1.0e5, 0.05, n, 0.0};
    L = span / (1.0 + 100.0 / spec.axial_stiffness);
    chain = SolveCableChain({0, 0, 0}, {span, 0, 0}, L, spec);
    tension = chain.tension_ee_end();
  }
};

// Lagrange's beaded string (e.g. Rayleigh, The Theory of Sound, 1877, §120; Brillouin, Wave
// Propagation in Periodic Structures, 1946, ch. 1): n−1 beads of mass m_b at spacing a under
// tension T: ω_k = 2·sqrt(T/(m_b·a))·sin(kπ/(2n)), k = 1..n−1. Here m_b = ρ·l (lumped) and a = span/n.
TEST(CableChain, LumpedTransverseFrequenciesAreTheBeadedString) {
  for (int n : {5, 12, 31}) {
    const TautString s(n);
    EXPECT_NEAR(s.tension, 100.0, 1e-9);
    const double m_b = s.spec.mass_per_length * s.L / n, a = s.span / n;
    for (int axis : {1, 2}) {
      const Eigen::VectorXd omega = ChainOmegas(s.chain, s.L, s.spec, MassModel::kLumped, axis);
      for (int k = 1; k < n; ++k) {
        const double expected = 2 * std::sqrt(s.tension / (m_b * a)) * std::sin(k * M_PI / (2 * n));
        EXPECT_NEAR(omega[k - 1], expected, 1e-9 * expected) << "n " << n << " k " << k;
      }
    }
  }
}

// The taut string (d'Alembert; any text, e.g. Irvine 1981 §3.2): f_k = k/(2·span)·sqrt(T/μ), μ the
// mass per stretched length. The beaded string approaches it with relative error (kπ/2n)²/6 + O(n⁻⁴).
TEST(CableChain, LumpedFrequenciesApproachTheTautString) {
  const int k = 2;
  double previous_error = 0.0;
  for (int n : {10, 20, 40, 80}) {
    const TautString s(n);
    const double mu = s.spec.mass_per_length * s.L / s.span;
    const double f_string = k / (2 * s.span) * std::sqrt(s.tension / mu);
    const double f = ChainOmegas(s.chain, s.L, s.spec, MassModel::kLumped, 1)[k - 1] / (2 * M_PI);
    const double error = (f_string - f) / f_string;  // the beaded string is lower
    const double x = k * M_PI / (2 * n);
    EXPECT_NEAR(error, x * x / 6, 0.05 * x * x / 6) << "n " << n;
    if (previous_error > 0) {
      EXPECT_NEAR(previous_error / error, 4.0, 0.05) << "n " << n;
    }
    previous_error = error;
  }
}

// Consistent mass (linear elements: element matrices (T/a)[[1,−1],[−1,1]] and (m_e/6)[[2,1],[1,2]];
// e.g. Cook, Malkus, Plesha, Concepts and Applications of FEA, 4th ed., §11.3, dispersion of the
// consistent-mass bar/string): ω_k² = (6T/(m_e·a))·(1 − cos θ)/(2 + cos θ), θ = kπ/n, m_e = ρ·l
// (the 6T/(ρa²) with the element mass ρ·a).
TEST(CableChain, ConsistentMassFrequenciesMatchTheirClosedForm) {
  for (int n : {6, 17}) {
    const TautString s(n);
    const double m_e = s.spec.mass_per_length * s.L / n, a = s.span / n;
    const Eigen::VectorXd omega = ChainOmegas(s.chain, s.L, s.spec, MassModel::kConsistent, 2);
    for (int k = 1; k < n; ++k) {
      const double theta = k * M_PI / n;
      const double expected =
          std::sqrt(6 * s.tension / (m_e * a) * (1 - std::cos(theta)) / (2 + std::cos(theta)));
      EXPECT_NEAR(omega[k - 1], expected, 1e-9 * expected) << "n " << n << " k " << k;
    }
  }
}

// Irvine's elastic catenary (H. M. Irvine, Cable Structures, MIT Press 1981, §1.2–1.4, eqs for an
// elastic cable with Lagrangian coordinate s and weight W = ρg per unstrained length): with the
// tension vector τ(s) = (H, V0 + W s) in the direction of increasing s,
//   x(s) = H s/EA + (H/W)[asinh((V0 + W s)/H) − asinh(V0/H)],
//   z(s) = (V0 s + W s²/2)/EA + (1/W)[sqrt(H² + (V0 + W s)²) − sqrt(H² + V0²)].
struct ElasticCatenary {
  double H, V0, W, EA;
  Eigen::Vector2d At(double s) const {
    const double V = V0 + W * s;
    return {H * s / EA + H / W * (std::asinh(V / H) - std::asinh(V0 / H)),
            (V0 * s + 0.5 * W * s * s) / EA + (std::hypot(H, V) - std::hypot(H, V0)) / W};
  }
};

// Solves the catenary through (0, 0) and (span, rise) for unstressed length L (2 × 2 Newton with
// difference Jacobian: independent of the chain code).
ElasticCatenary SolveCatenary(double span, double rise, double L, double W, double EA) {
  ElasticCatenary c{W * L, -0.5 * W * L, W, EA};
  for (int it = 0; it < 100; ++it) {
    const Eigen::Vector2d r = c.At(L) - Eigen::Vector2d(span, rise);
    if (r.norm() < 1e-13 * span) break;
    Eigen::Matrix2d J;
    for (int j = 0; j < 2; ++j) {
      ElasticCatenary p = c, m = c;
      const double h = 1e-6 * std::max(std::abs(j == 0 ? c.H : c.V0), 1.0);
      (j == 0 ? p.H : p.V0) += h;
      (j == 0 ? m.H : m.V0) -= h;
      J.col(j) = (p.At(L) - m.At(L)) / (2 * h);
    }
    const Eigen::Vector2d step = -J.lu().solve(r);
    double alpha = 1.0;
    while (c.H + alpha * step[0] <= 0) alpha *= 0.5;
    c.H += alpha * step[0];
    c.V0 += alpha * step[1];
  }
  return c;
}

// The FE chain converges to the elastic catenary at the rate of the chain solution: the nodal
// weights are a midpoint quadrature of the distributed weight, so the node positions (at s = k·l)
// and the end forces (element tension plus the end node's weight share) converge as O(n⁻²).
TEST(CableChain, ConvergesToIrvinesElasticCatenary) {
  const double span = 100.0, rise = 20.0, L = 108.0, EA = 2.0e5, rho = 1.0, g = 9.81;
  const ElasticCatenary exact = SolveCatenary(span, rise, L, rho * g, EA);
  std::vector<double> shape_errors, force_errors;
  for (int n : {8, 16, 32, 64}) {
    const CableSpec spec{EA, rho, n, g};
    const CableChain chain = SolveCableChain({0, 0, 0}, {span, 0, rise}, L, spec);
    double shape_error = 0.0;
    for (int k = 1; k < n; ++k) {
      const Eigen::Vector2d p = exact.At(k * L / n);
      shape_error = std::max(shape_error, (Eigen::Vector2d(chain.nodes(0, k), chain.nodes(2, k)) - p).norm());
      EXPECT_NEAR(chain.nodes(1, k), 0.0, 1e-12);
    }
    // The anchor's reaction: the first element's pull plus the anchor node's weight share.
    const Eigen::Vector3d anchor_force = chain.force_on_anchor - 0.5 * rho * g * L / n * Eigen::Vector3d::UnitZ();
    force_errors.push_back((Eigen::Vector2d(anchor_force.x(), anchor_force.z()) -
                            Eigen::Vector2d(exact.H, exact.V0)).norm() / exact.H);
    shape_errors.push_back(shape_error / span);
  }
  for (std::size_t j = 1; j < shape_errors.size(); ++j) {
    EXPECT_NEAR(std::log2(shape_errors[j - 1] / shape_errors[j]), 2.0, 0.1) << j;
    EXPECT_NEAR(std::log2(force_errors[j - 1] / force_errors[j]), 2.0, 0.1) << j;
  }
  std::printf("elastic catenary, n = 64: shape error %.3g (of the span), end force error %.3g (of H)\n",
              shape_errors.back(), force_errors.back());
}

// Irvine & Caughey (1974), "The linear theory of free vibrations of a suspended cable", Proc. R.
// Soc. A 341; Irvine 1981 §3.3: a shallow level cable, span l, horizontal tension H, mass m per
// length: out-of-plane ω_k = (kπ/l)·sqrt(H/m); antisymmetric in-plane ω = (2kπ/l)·sqrt(H/m);
// symmetric in-plane ω = (β/l)·sqrt(H/m) with tan(β/2) = β/2 − (4/λ²)(β/2)³,
// λ² = (mgl/H)²·l/(H·L_e/EA), L_e = l·(1 + 8(d/l)²), d = mgl²/(8H).
double IrvineSymmetricBeta(double lambda2) {
  auto f = [&](double b) { return std::tan(b / 2) - b / 2 + 4 / lambda2 * std::pow(b / 2, 3); };
  double lo = M_PI + 1e-9, hi = 2 * M_PI;  // λ² < 4π²: the first root lies in (π, 2π)
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (f(mid) < 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

TEST(CableChain, SaggingCableFrequenciesApproachIrvines) {
  const double span = 100.0, rho = 1.0, g = 9.81, EA = 4.8e7;
  const double H_target = rho * g * span * span / (8 * 0.01 * span);  // sag ratio d/l = 1/100
  // Unstressed length for that H (level elastic catenary, V0 = −W L/2): 1-D Newton.
  double L = span;
  for (int it = 0; it < 50; ++it) {
    const ElasticCatenary c{H_target, -0.5 * rho * g * L, rho * g, EA};
    const double r = c.At(L).x() - span, h = 1e-7 * L;
    const ElasticCatenary cp{H_target, -0.5 * rho * g * (L + h), rho * g, EA};
    L -= r / ((cp.At(L + h).x() - span - r) / h);
  }
  std::vector<double> errors[3];
  double lambda2 = 0.0, sag_ratio = 0.0;
  for (int n : {20, 40, 80, 160}) {
    const CableSpec spec{EA, rho, n, g};
    const CableChain chain = SolveCableChain({0, 0, 0}, {span, 0, 0}, L, spec);
    const double H = chain.element_tension(0, 0);
    const double d_over_l = rho * g * span / (8 * H);
    lambda2 = std::pow(rho * g * span / H, 2) * span / (H * span * (1 + 8 * d_over_l * d_over_l) / EA);
    const double scale = std::sqrt(H / rho) / span;  // ω = β·scale
    const Eigen::MatrixXd K = CableChainInteriorStiffness(chain.nodes, L, spec);
    const Eigen::MatrixXd M = CableChainInteriorMass(L, spec, MassModel::kLumped);
    const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> solver(K, M);
    std::vector<double> in_plane, out_of_plane;
    for (int j = 0; j < solver.eigenvalues().size(); ++j) {
      const Eigen::VectorXd v = solver.eigenvectors().col(j);
      double y = 0.0;
      for (int r = 1; r < v.size(); r += 3) y += v[r] * v[r];
      (y > 0.5 * v.squaredNorm() ? out_of_plane : in_plane).push_back(std::sqrt(solver.eigenvalues()[j]));
    }
    errors[0].push_back(out_of_plane[0] / (M_PI * scale) - 1);
    errors[1].push_back(in_plane[0] / (IrvineSymmetricBeta(lambda2) * scale) - 1);
    errors[2].push_back(in_plane[1] / (2 * M_PI * scale) - 1);
    sag_ratio = d_over_l;
  }
  EXPECT_GT(lambda2, 10.0);  // a case where the symmetric mode is far from the taut string's
  EXPECT_LT(lambda2, 4 * M_PI * M_PI);
  for (int mode = 0; mode < 3; ++mode) {
    const std::vector<double>& e = errors[mode];
    // The FE values converge as O(n⁻²) (successive differences shrink 4×) ...
    for (std::size_t j = 2; j < e.size(); ++j) {
      EXPECT_NEAR((e[j - 1] - e[j - 2]) / (e[j] - e[j - 1]), 4.0, 0.3) << "mode family " << mode;
    }
    // ... to a limit (Richardson) that agrees with the shallow-cable theory within its own
    // neglected order, the L_e correction 8(d/l)² (here 8e-4).
    const double limit = e[3] + (e[3] - e[2]) / 3;
    EXPECT_LT(std::abs(limit), 8 * sag_ratio * sag_ratio) << "mode family " << mode;
    std::printf("Irvine mode family %d: FE/Irvine - 1 = %.2e (n = 160), extrapolated %.2e\n", mode,
                e[3], limit);
  }
}

// The chain's derivatives against central differences of its own equilibrium.
TEST(CableChain, EndStiffnessAndLengthSensitivityMatchDifferences) {
  const CableSpec spec{859200.0, 0.0419, 7, 9.81};
  const Eigen::Vector3d anchor(20, 15, 10), end(3.1, -2.4, 0.7);
  // Strain 1e-3 (T ≈ 860 N): taut enough that the sag's nonlinearity (T ∝ slack^(-1/2) near a
  // slack cable) keeps the differences' truncation error small at the standard step.
  const double L = 0.999 * (anchor - end).norm();
  const CableChain chain = SolveCableChain(anchor, end, L, spec);
  const Eigen::MatrixXd fd_end = -CentralDifferences(
      [&](const Eigen::VectorXd& p) -> Eigen::VectorXd {
        return SolveCableChain(anchor, p, L, spec).force_on_end;
      },
      Eigen::VectorXd(end));
  EXPECT_TRUE(MatricesNear(chain.end_stiffness, fd_end, 1e-6));
  const Eigen::MatrixXd fd_L = CentralDifferences(
      [&](const Eigen::VectorXd& l) -> Eigen::VectorXd {
        return SolveCableChain(anchor, end, l[0], spec).force_on_end;
      },
      Eigen::VectorXd::Constant(1, L));
  EXPECT_TRUE(MatricesNear(chain.dforce_on_end_dlength, fd_L, 1e-6));
  // Interior forces vanish at the equilibrium (to round-off of EA/l·eps·|x|).
  EXPECT_LT(CableChainInteriorForces(chain.nodes, L, spec).cwiseAbs().maxCoeff(), 1e-8);
}

}  // namespace
}  // namespace cdpm
