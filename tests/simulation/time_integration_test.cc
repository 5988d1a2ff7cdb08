#include "cdpm/design/time_integration.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <vector>

#include <Eigen/Dense>

#include "simulation/discrete_fit.h"

namespace cdpm {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A chain of `n` equal masses m between two fixed walls, n + 1 equal springs with force
// k δ + k3 δ³ (δ: elongation) and optional viscous dampers c per spring. Linear (k3 = 0) closed
// form: ω_j = 2 sqrt(k/m) sin(jπ / (2(n+1))), shape φ_i = sin(i j π/(n+1)) (the beaded string,
// e.g. Meirovitch, Fundamentals of Vibrations, §8.2).
class SpringChain final : public SecondOrderSystem {
 public:
  SpringChain(int n, double m, double k, double k3, double c = 0.0)
      : n_(n), m_(m), k_(k), k3_(k3), c_(c) {
    std::vector<Eigen::Triplet<double>> t;
    for (int i = 0; i < n; ++i) {
      t.emplace_back(i, i, 1.0);
      if (i + 1 < n) {
        t.emplace_back(i, i + 1, 1.0);
        t.emplace_back(i + 1, i, 1.0);
      }
    }
    pattern_.resize(n, n);
    pattern_.setFromTriplets(t.begin(), t.end());
    pattern_.makeCompressed();
  }
  int num_dofs() const override { return n_; }
  const Eigen::SparseMatrix<double>& pattern() const override { return pattern_; }
  bool has_damping() const override { return c_ > 0; }
  bool mass_is_diagonal() const override { return report_diagonal_; }
  // false: the integrators take the general (non-diagonal mass) path for the same diagonal M.
  void set_report_diagonal(bool diagonal) { report_diagonal_ = diagonal; }

  void Evaluate(double, const Eigen::VectorXd& x, const Eigen::VectorXd& v, Eigen::VectorXd* f,
                Eigen::SparseMatrix<double>* stiffness,
                Eigen::SparseMatrix<double>* damping) override {
    f->setZero(n_);
    if (stiffness) stiffness->coeffs().setZero();
    if (damping) damping->coeffs().setZero();
    for (int s = 0; s <= n_; ++s) {  // spring s between mass s−1 and mass s (walls at −1, n)
      const int a = s - 1, b = s;
      const double xa = a >= 0 ? x[a] : 0.0, xb = b < n_ ? x[b] : 0.0;
      const double va = a >= 0 ? v[a] : 0.0, vb = b < n_ ? v[b] : 0.0;
      const double d = xb - xa;
      const double force = k_ * d + k3_ * d * d * d + c_ * (vb - va);  // tension
      const double kt = k_ + 3.0 * k3_ * d * d;
      if (a >= 0) (*f)[a] += force;
      if (b < n_) (*f)[b] -= force;
      auto add = [&](Eigen::SparseMatrix<double>* mat, double value) {
        if (!mat) return;
        if (a >= 0) mat->coeffRef(a, a) += value;
        if (b < n_) mat->coeffRef(b, b) += value;
        if (a >= 0 && b < n_) {
          mat->coeffRef(a, b) -= value;
          mat->coeffRef(b, a) -= value;
        }
      };
      add(stiffness, kt);
      add(damping, c_);
    }
  }
  void Mass(double, Eigen::SparseMatrix<double>* mass) override {
    *mass = pattern_;
    mass->coeffs().setZero();
    for (int i = 0; i < n_; ++i) mass->coeffRef(i, i) = m_;
  }

  double Energy(const Eigen::VectorXd& x, const Eigen::VectorXd& v) const {
    double e = 0.5 * m_ * v.squaredNorm();
    for (int s = 0; s <= n_; ++s) {
      const double d = (s < n_ ? x[s] : 0.0) - (s > 0 ? x[s - 1] : 0.0);
      e += 0.5 * k_ * d * d + 0.25 * k3_ * d * d * d * d;
    }
    return e;
  }
  double Frequency(int j) const {
    return 2.0 * std::sqrt(k_ / m_) * std::sin(j * kPi / (2.0 * (n_ + 1)));
  }
  Eigen::VectorXd Shape(int j) const {
    Eigen::VectorXd phi(n_);
    for (int i = 0; i < n_; ++i) phi[i] = std::sin((i + 1) * j * kPi / (n_ + 1));
    return phi;
  }

 private:
  int n_;
  double m_, k_, k3_, c_;
  bool report_diagonal_ = true;
  Eigen::SparseMatrix<double> pattern_;
};

using testing::FitDiscretePair;

TEST(GeneralizedAlphaAccuracy, RhoOneIsTheTrapezoidalRule) {
  // Newmark average acceleration (β = 1/4, γ = 1/2): |λ| = 1 and Ω̄ = 2 atan(Ω/2)
  // (Hughes, The Finite Element Method, §9.3), so T̄/T − 1 = Ω / (2 atan(Ω/2)) − 1.
  for (double omega_h : {0.01, 0.1, 0.5, 1.0, 3.0}) {
    const OscillatorAccuracy acc = GeneralizedAlphaAccuracy(1.0, omega_h);
    EXPECT_NEAR(acc.spectral_radius, 1.0, 1e-12) << omega_h;
    EXPECT_NEAR(acc.damping_ratio, 0.0, 1e-12) << omega_h;
    const double expected = omega_h / (2.0 * std::atan(0.5 * omega_h)) - 1.0;
    EXPECT_NEAR(acc.period_ratio, expected, 1e-12 * (1 + expected)) << omega_h;
  }
}

TEST(GeneralizedAlphaAccuracy, HighFrequencyRadiusIsRhoInfAndLowFrequencyIsSecondOrder) {
  for (double rho : {0.0, 0.5, 0.8, 0.9}) {
    // Chung & Hulbert's defining property: ρ(A) → ρ∞ as Ω → ∞. Their parameters make the three
    // roots coincide at Ω = ∞ (a triple root), so an O(Ω⁻²) perturbation moves them by
    // O(Ω^(−2/3)): 1e-4 at Ω = 1e6.
    EXPECT_NEAR(GeneralizedAlphaAccuracy(rho, 1e6).spectral_radius, rho, 2e-4) << rho;
    // Second-order accuracy: the period error is O(Ω²) (halving Ω divides it by 4), and the
    // algorithmic damping ratio of this family is O(Ω³) (halving Ω divides it by 8).
    const OscillatorAccuracy a = GeneralizedAlphaAccuracy(rho, 0.02);
    const OscillatorAccuracy b = GeneralizedAlphaAccuracy(rho, 0.01);
    EXPECT_NEAR(a.period_ratio / b.period_ratio, 4.0, 0.02) << rho;
    if (rho < 1.0) {
      EXPECT_NEAR(a.damping_ratio / b.damping_ratio, 8.0, 0.1) << rho;
    }
    // Dissipation grows with Ω (the point of the method).
    EXPECT_GT(b.spectral_radius, a.spectral_radius) << rho;
  }
}

TEST(GeneralizedAlphaIntegrator, LinearOscillatorFollowsTheAmplificationMatrix) {
  // One mass of a 1-mass chain: ω² = 2k/m. The integrator's discrete response must be the
  // principal eigenvalue of the closed-form amplification matrix (period and damping).
  const double m = 1.0, k = 2.0 * kPi * kPi;  // ω = 2π
  SpringChain oscillator(1, m, k, 0.0);
  const double omega = std::sqrt(2.0 * k / m);
  for (double rho : {0.6, 0.9, 1.0}) {
    for (double omega_h : {0.05, 0.3, 1.0}) {
      const double h = omega_h / omega;
      GeneralizedAlphaIntegrator integrator(&oscillator, rho, 10, 1e-13);
      integrator.Initialize(0.0, Eigen::VectorXd::Constant(1, 1.0), Eigen::VectorXd::Zero(1));
      std::vector<double> x;
      for (int step = 0; step < 600; ++step) {
        const IntegratorStats stats = integrator.Step(h);
        ASSERT_TRUE(stats.converged);
        if (step >= 100) x.push_back(integrator.x()[0]);  // the spurious root has died out
      }
      const std::complex<double> s = std::log(FitDiscretePair(x));
      const OscillatorAccuracy expected = GeneralizedAlphaAccuracy(rho, omega_h);
      EXPECT_NEAR(omega_h / s.imag() - 1.0, expected.period_ratio, 1e-8)
          << "rho " << rho << " Ω " << omega_h;
      EXPECT_NEAR(-s.real() / s.imag(), expected.damping_ratio, 1e-8)
          << "rho " << rho << " Ω " << omega_h;
    }
  }
}

TEST(Integrators, ChainModeMatchesTheBeadedStringClosedForm) {
  // Mode 2 of a 6-mass chain: x(t) = ε φ cos(ω t). RK4's global error is O((ωh)⁴ ωt); the
  // trapezoidal rule (ρ∞ = 1) keeps the amplitude and lags in phase by ω t · (T̄/T − 1).
  SpringChain chain(6, 0.5, 800.0, 0.0);
  const int j = 2;
  const double omega = chain.Frequency(j);
  const Eigen::VectorXd phi = chain.Shape(j);
  const double h = 1e-3, t_end = 2.0;
  const int steps = static_cast<int>(std::lround(t_end / h));
  Rk4Integrator rk4(&chain);
  GeneralizedAlphaIntegrator trapezoid(&chain, 1.0, 10, 1e-13);
  rk4.Initialize(0.0, phi, Eigen::VectorXd::Zero(6));
  trapezoid.Initialize(0.0, phi, Eigen::VectorXd::Zero(6));
  for (int i = 0; i < steps; ++i) {
    rk4.Step(h);
    ASSERT_TRUE(trapezoid.Step(h).converged);
  }
  const double phase = omega * t_end;
  const Eigen::VectorXd exact = phi * std::cos(phase);
  // RK4: |error| ≤ (ωh)⁴/120 · ωt per unit amplitude (leading phase-error term of RK4).
  const double rk4_bound = std::pow(omega * h, 4) / 120.0 * phase;
  EXPECT_LT((rk4.x() - exact).lpNorm<Eigen::Infinity>(), rk4_bound);
  const double lag = phase * GeneralizedAlphaAccuracy(1.0, omega * h).period_ratio;
  const Eigen::VectorXd lagged = phi * std::cos(phase / (1.0 + lag / phase));
  EXPECT_LT((trapezoid.x() - lagged).lpNorm<Eigen::Infinity>(), 1e-9);
  EXPECT_GT((trapezoid.x() - exact).lpNorm<Eigen::Infinity>(), 1e-6);  // the lag is visible
}

// Total energy of the nonlinear (k3 > 0) chain from a large initial displacement, 10 s.
struct EnergyRun {
  double max_drift = 0;  // max |E(t) − E(0)| / E(0)
};
template <typename Integrator>
EnergyRun RunEnergy(SpringChain* chain, Integrator* integrator, double h) {
  const Eigen::VectorXd x0 = 0.05 * chain->Shape(1) + 0.02 * chain->Shape(3);
  const Eigen::VectorXd v0 = Eigen::VectorXd::Zero(x0.size());
  integrator->Initialize(0.0, x0, v0);
  const double e0 = chain->Energy(x0, v0);
  EnergyRun run;
  const int steps = static_cast<int>(std::lround(10.0 / h));
  for (int i = 0; i < steps; ++i) {
    integrator->Step(h);
    run.max_drift =
        std::max(run.max_drift, std::abs(chain->Energy(integrator->x(), integrator->v()) - e0) / e0);
  }
  return run;
}

TEST(Integrators, EnergyOfANonlinearChainConvergesAtTheIntegratorsOrder) {
  // Hardening springs: the cubic term is ~40 % of the linear one at the initial stretch.
  SpringChain chain(6, 0.5, 800.0, 2.0e6);
  const double h = 2e-3;
  GeneralizedAlphaIntegrator ga_h(&chain, 1.0, 20, 1e-13), ga_h2(&chain, 1.0, 20, 1e-13);
  Rk4Integrator rk_h(&chain), rk_h2(&chain);
  const EnergyRun ga1 = RunEnergy(&chain, &ga_h, h), ga2 = RunEnergy(&chain, &ga_h2, h / 2);
  const EnergyRun rk1 = RunEnergy(&chain, &rk_h, h), rk2 = RunEnergy(&chain, &rk_h2, h / 2);
  // Trapezoidal rule: energy error O(h²) and bounded (no secular drift).
  EXPECT_NEAR(ga1.max_drift / ga2.max_drift, 4.0, 1.0);
  // RK4 dissipates: |R(iΩ)|² = 1 − Ω⁶/72 + O(Ω⁸) per step, so over t the relative energy loss
  // is ≈ t ω⁶ h⁵ / 72 (fifth order globally: halving h divides it by 32), with ω at most the
  // Gershgorin bound of the stiffest (initial) state.
  EXPECT_NEAR(rk1.max_drift / rk2.max_drift, 32.0, 6.0);
  Rk4Integrator probe(&chain);
  probe.Initialize(0.0, 0.05 * chain.Shape(1) + 0.02 * chain.Shape(3), Eigen::VectorXd::Zero(6));
  const double omega_max = probe.MaxFrequencyBound();
  const double t = 10.0;
  EXPECT_LT(rk1.max_drift, t * std::pow(omega_max, 6) * std::pow(h, 5) / 72.0);
  // The trapezoidal rule is exact for the quadratic energy; its error is the trapezoid quadrature
  // of each spring's quartic work, U'''Δδ³/12 = k3 δ Δδ³/2 per step with Δδ ≈ δ̇h. Summed over a
  // quarter period of δ = A cos ωt (where it stops growing): k3 A⁴ (ωh)²/8 ≤ (ωh)²/2 · E.
  EXPECT_LT(ga1.max_drift, std::pow(omega_max * h, 2) / 2.0);
  std::printf("energy drift: trapezoid %.3g, %.3g; rk4 %.3g, %.3g; omega_max h %.3g\n",
              ga1.max_drift, ga2.max_drift, rk1.max_drift, rk2.max_drift, omega_max * h);
}

TEST(Integrators, ImplicitAndExplicitAgreeOnANonlinearDampedChain) {
  SpringChain chain(8, 0.5, 800.0, 2.0e6, 0.5);
  const Eigen::VectorXd x0 = 0.05 * chain.Shape(1), v0 = 0.3 * chain.Shape(2);
  const double h = 1e-4;
  GeneralizedAlphaIntegrator ga(&chain, 0.9, 20, 1e-13);
  Rk4Integrator rk4(&chain);
  ga.Initialize(0.0, x0, v0);
  rk4.Initialize(0.0, x0, v0);
  double max_diff = 0.0;
  for (int i = 0; i < 5000; ++i) {
    ASSERT_TRUE(ga.Step(h).converged);
    rk4.Step(h);
    max_diff = std::max(max_diff, (ga.x() - rk4.x()).lpNorm<Eigen::Infinity>());
  }
  // Generalised-α's global error is O(h²) (ω_max h ≈ 0.16 here): ~1e-5 of the 5e-2 amplitude.
  EXPECT_LT(max_diff, 5e-2 * 1e-3);
}

TEST(GeneralizedAlphaIntegrator, DiagonalMassPassesAreTheGeneralPathBitForBit) {
  // The one-pass Newmark update and residual for a diagonal mass keep the general path's order of
  // operations: the same states, exactly, undamped and damped, through slow and fast contraction.
  for (const double c : {0.0, 0.5}) {
    SpringChain diagonal(8, 0.5, 800.0, 2.0e6, c), general(8, 0.5, 800.0, 2.0e6, c);
    general.set_report_diagonal(false);
    const Eigen::VectorXd x0 = 0.05 * diagonal.Shape(1), v0 = 0.3 * diagonal.Shape(2);
    GeneralizedAlphaIntegrator a(&diagonal, 0.6, 20, 1e-12), b(&general, 0.6, 20, 1e-12);
    a.Initialize(0.0, x0, v0);
    b.Initialize(0.0, x0, v0);
    int iterations = 0;
    for (int i = 0; i < 2000; ++i) {
      const IntegratorStats sa = a.Step(2e-4), sb = b.Step(2e-4);
      ASSERT_TRUE(sa.converged && sb.converged);
      ASSERT_EQ(sa.iterations, sb.iterations) << i;
      ASSERT_EQ(sa.correction, sb.correction) << i;
      iterations += sa.iterations;
    }
    EXPECT_GT(iterations, 2000);  // Newton did iterate (the residual path was exercised)
    EXPECT_EQ(a.x(), b.x()) << c;
    EXPECT_EQ(a.v(), b.v()) << c;
    EXPECT_EQ(a.a(), b.a()) << c;
    EXPECT_GT(a.x().lpNorm<Eigen::Infinity>(), 1e-3);  // still moving
  }
}

}  // namespace
}  // namespace cdpm
