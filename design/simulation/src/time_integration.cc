#include "cdpm/design/time_integration.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <complex>

#include "cdpm/runtime/demand.h"

namespace cdpm {
namespace {

// Values of a matrix with the pattern of `like` (same structure, same nonzero order).
void RequireSamePattern(const Eigen::SparseMatrix<double>& a, const Eigen::SparseMatrix<double>& b) {
  CDPM_DEMAND(a.rows() == b.rows() && a.cols() == b.cols() && a.nonZeros() == b.nonZeros());
}

SecondOrderSystem* NotNull(SecondOrderSystem* system) {
  CDPM_DEMAND(system != nullptr);
  return system;
}

}  // namespace

GeneralizedAlphaParameters GeneralizedAlphaParameters::FromRhoInf(double rho_inf) {
  CDPM_DEMAND(rho_inf >= 0.0 && rho_inf <= 1.0);
  GeneralizedAlphaParameters p;
  p.alpha_m = (2.0 * rho_inf - 1.0) / (rho_inf + 1.0);
  p.alpha_f = rho_inf / (rho_inf + 1.0);
  p.gamma = 0.5 - p.alpha_m + p.alpha_f;
  p.beta = 0.25 * (1.0 - p.alpha_m + p.alpha_f) * (1.0 - p.alpha_m + p.alpha_f);
  return p;
}

OscillatorAccuracy GeneralizedAlphaAccuracy(double rho_inf, double omega_h) {
  // The scheme on ẍ + ω²x = 0 with state z = (x, h v, h² a), Ω = ωh:
  //   (1−α_m) a1 + α_m a0 + ω² ((1−α_f) x1 + α_f x0) = 0
  //   x1 = x0 + h v0 + h² ((1/2 − β) a0 + β a1),   v1 = v0 + h ((1−γ) a0 + γ a1)
  // i.e. L z1 = R z0, amplification matrix A = L⁻¹ R.
  const GeneralizedAlphaParameters p = GeneralizedAlphaParameters::FromRhoInf(rho_inf);
  const double w2 = omega_h * omega_h;
  Eigen::Matrix3d l, r;
  l << w2 * (1 - p.alpha_f), 0, 1 - p.alpha_m,  //
      1, 0, -p.beta,                            //
      0, 1, -p.gamma;
  r << -w2 * p.alpha_f, 0, -p.alpha_m,  //
      1, 1, 0.5 - p.beta,               //
      0, 1, 1 - p.gamma;
  const Eigen::Matrix3d a = l.partialPivLu().solve(r);
  const Eigen::Vector3cd lambda = a.eigenvalues();
  OscillatorAccuracy out;
  int principal = -1;
  for (int i = 0; i < 3; ++i) {
    out.spectral_radius = std::max(out.spectral_radius, std::abs(lambda[i]));
    // The principal roots are the complex pair (the spurious root is real for these parameters
    // below the bifurcation); take the one with positive imaginary part.
    if (lambda[i].imag() > 0 && (principal < 0 || std::abs(lambda[i]) > std::abs(lambda[principal])))
      principal = i;
  }
  if (principal < 0) return out;  // no oscillatory root (Ω beyond the bifurcation)
  const std::complex<double> s = std::log(lambda[principal]);
  // Chung & Hulbert's convention: λ = exp(Ω̄(−ξ̄ ± i)), Ω̄ = ω̄h, T̄ = 2π/ω̄.
  out.damping_ratio = -s.real() / s.imag();
  out.period_ratio = omega_h / s.imag() - 1.0;
  return out;
}

// ---------------------------------------------------------------------------------------------

GeneralizedAlphaIntegrator::GeneralizedAlphaIntegrator(SecondOrderSystem* system, double rho_inf,
                                                       int max_iterations, double tolerance)
    : system_(NotNull(system)),
      p_(GeneralizedAlphaParameters::FromRhoInf(rho_inf)),
      max_iterations_(max_iterations),
      tolerance_(tolerance),
      solver_(system_->pattern()) {
  CDPM_DEMAND(max_iterations_ >= 1 && tolerance_ > 0);
  const int n = system_->num_dofs();
  for (Eigen::VectorXd* vec : {&x_, &v_, &a_, &f_, &x1_, &v1_, &a1_, &f1_, &residual_, &dx_, &inertia_})
    vec->setZero(n);
  for (Eigen::VectorXd& previous : previous_a_) previous.setZero(n);
  mass_ = system_->pattern();
  stiffness_ = mass_;
  damping_ = mass_;
  jacobian_ = mass_;
  damping_.coeffs().setZero();
  if (system_->mass_is_diagonal()) {
    CDPM_DEMAND(mass_.isCompressed());
    mass_diagonal_index_.assign(n, -1);
    for (int col = 0; col < n; ++col) {
      for (int e = mass_.outerIndexPtr()[col]; e < mass_.outerIndexPtr()[col + 1]; ++e) {
        if (mass_.innerIndexPtr()[e] == col) mass_diagonal_index_[col] = e;
      }
      CDPM_DEMAND(mass_diagonal_index_[col] >= 0);
    }
  }
}

void GeneralizedAlphaIntegrator::NewmarkIterate(double h) {
  const double beta = p_.beta, gamma = p_.gamma;
  // 1/(β h²) once: a multiplication per dof instead of a division.
  const double inverse_bh2 = 1.0 / (beta * h * h);
  if (mass_diagonal_index_.empty()) {
    a1_ = (x1_ - x_ - h * v_ - (h * h * (0.5 - beta)) * a_) * inverse_bh2;
    v1_ = v_ + (h * (1.0 - gamma)) * a_ + (h * gamma) * a1_;
    return;
  }
  // The same expressions in one pass, element by element in the same order of operations.
  const double ca = h * h * (0.5 - beta), cv0 = h * (1.0 - gamma), cv1 = h * gamma;
  const Eigen::Index n = x_.size();
  const double *x = x_.data(), *v = v_.data(), *a = a_.data(), *x1 = x1_.data();
  double *a1 = a1_.data(), *v1 = v1_.data();
  for (Eigen::Index i = 0; i < n; ++i) {
    a1[i] = (x1[i] - x[i] - h * v[i] - ca * a[i]) * inverse_bh2;
    v1[i] = v[i] + cv0 * a[i] + cv1 * a1[i];
  }
}

void GeneralizedAlphaIntegrator::NegativeResidual() {
  const double am = p_.alpha_m, af = p_.alpha_f;
  if (system_->mass_depends_on_state()) {
    // M(x): the inertial forces averaged, M1 a1 at the iterate and M0 a0 kept from the last
    // state (M1 (1−α_m) a1 + M1 α_m a0 would err by (M1 − M0) a0 = O(h) and make the scheme
    // first order on a rotating body).
    residual_ = (1.0 - af) * f1_ + af * f_ - am * inertial_force_;
    inertia_ = (1.0 - am) * a1_;
    residual_.noalias() -= mass_ * inertia_;
    return;
  }
  if (mass_diagonal_index_.empty()) {
    residual_ = (1.0 - af) * f1_ + af * f_;
    inertia_ = (1.0 - am) * a1_ + am * a_;
    residual_.noalias() -= mass_ * inertia_;
    return;
  }
  // Diagonal M: M·inertia is the diagonal times it (the pattern's other entries are zeros, whose
  // products add nothing), in one pass.
  const Eigen::Index n = x_.size();
  const double *f1 = f1_.data(), *f = f_.data(), *a1 = a1_.data(), *a = a_.data();
  const double* m = mass_.valuePtr();
  const Eigen::Index* diagonal = mass_diagonal_index_.data();
  double* r = residual_.data();
  for (Eigen::Index i = 0; i < n; ++i) {
    const double inertia = (1.0 - am) * a1[i] + am * a[i];
    r[i] = ((1.0 - af) * f1[i] + af * f[i]) - m[diagonal[i]] * inertia;
  }
}

void GeneralizedAlphaIntegrator::Initialize(double t, const Eigen::VectorXd& x,
                                            const Eigen::VectorXd& v) {
  CDPM_DEMAND(x.size() == x_.size() && v.size() == v_.size());
  t_ = t;
  x_ = x;
  v_ = v;
  factorized_ = false;
  system_->Evaluate(t_, x_, v_, &f_, nullptr, nullptr);
  system_->MassAt(t_, x_, &mass_);
  RequireSamePattern(mass_, jacobian_);
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> mass_solver(mass_);
  CDPM_DEMAND(mass_solver.info() == Eigen::Success);
  a_ = mass_solver.solve(f_);
  if (system_->mass_depends_on_state()) inertial_force_ = mass_ * a_;
  history_ = 0;
}

void GeneralizedAlphaIntegrator::RefreshForce() {
  system_->Evaluate(t_, x_, v_, &f_, nullptr, nullptr);
  history_ = 0;  // the forcing jumped: the accelerations before do not extrapolate
}

IntegratorStats GeneralizedAlphaIntegrator::Step(double h) {
  CDPM_DEMAND(h > 0);
  const double am = p_.alpha_m, af = p_.alpha_f, beta = p_.beta, gamma = p_.gamma;
  const double t1 = t_ + h;
  const bool damped = system_->has_damping();
  // Newmark: a1 = (x1 − x̂)/(β h²), v1 = v̂ + γ h a1 with the predictors x̂, v̂ below.
  // Residual: M1 ((1−α_m) a1 + α_m a0) − ((1−α_f) f(t1, x1, v1) + α_f f0) = 0 in x1.
  // Jacobian: (1−α_m)/(β h²) M1 + (1−α_f) (K1 + γ/(β h) C1).
  const double c_m = (1.0 - am) / (beta * h * h);
  const double c_c = (1.0 - af) * gamma / (beta * h);
  const double c_k = 1.0 - af;
  const bool moving_mass = system_->mass_depends_on_state();
  if (!moving_mass) system_->Mass(t1, &mass_);
  Predict(h);
  IntegratorStats stats;
  stats.converged = false;
  // Modified Newton: the factorised Jacobian is kept from earlier iterations and steps while it
  // contracts well (the tangent changes little over a step); it is refreshed at the current
  // iterate when the correction shrinks by less than kRefreshRatio, or when h changed.
  constexpr double kRefreshRatio = 0.1;
  if (factorized_ && c_m != factorized_c_m_) factorized_ = false;
  double previous_correction = INFINITY;
  for (int it = 1; it <= max_iterations_; ++it) {
    // x̂ = x0 + h v0 + h² (1/2 − β) a0, v̂ = v0 + h (1 − γ) a0.
    NewmarkIterate(h);
    if (moving_mass) system_->MassAt(t1, x1_, &mass_);
    const bool refresh = !factorized_;
    system_->Evaluate(t1, x1_, v1_, &f1_, refresh ? &stiffness_ : nullptr,
                      refresh && damped ? &damping_ : nullptr);
    NegativeResidual();  // = −R
    if (refresh) {
      RequireSamePattern(stiffness_, jacobian_);
      double* j = jacobian_.valuePtr();
      const double* m = mass_.valuePtr();
      const double* k = stiffness_.valuePtr();
      const double* c = damping_.valuePtr();
      const Eigen::Index nnz = jacobian_.nonZeros();
      if (damped) {
        for (Eigen::Index e = 0; e < nnz; ++e) j[e] = c_m * m[e] + c_k * k[e] + c_c * c[e];
      } else {
        for (Eigen::Index e = 0; e < nnz; ++e) j[e] = c_m * m[e] + c_k * k[e];
      }
      if (!solver_.Factorize(jacobian_.valuePtr())) break;
      factorized_ = true;
      factorized_c_m_ = c_m;
      ++stats.factorizations;
    }
    solver_.Solve(residual_, &dx_);
    stats.iterations = it;
    {
      double* x1 = x1_.data();
      const double* dx = dx_.data();
      double correction = 0.0;
      bool nan = false;
      for (Eigen::Index i = 0; i < dx_.size(); ++i) {
        x1[i] += dx[i];
        nan = nan || std::isnan(dx[i]);
        correction = std::max(correction, std::abs(dx[i]));
      }
      stats.correction = nan ? NAN : correction;  // max |Δx| (x1 += Δx in the same pass)
    }
    if (!std::isfinite(stats.correction)) break;
    if (stats.correction <= tolerance_) {
      stats.converged = true;
      break;
    }
    // Slow contraction: refresh the tangent at the new iterate (this becomes full Newton when the
    // step is strongly nonlinear, e.g. an element going slack).
    if (stats.correction > kRefreshRatio * previous_correction) factorized_ = false;
    previous_correction = stats.correction;
  }
  if (!stats.converged) factorized_ = false;
  // Not converged: the state stays at t (the caller may retry with smaller steps).
  if (!stats.converged) return stats;
  NewmarkIterate(h);
  system_->Evaluate(t1, x1_, v1_, &f1_, nullptr, nullptr);
  t_ = t1;
  x_.swap(x1_);
  v_.swap(v1_);
  if (moving_mass) {
    system_->MassAt(t1, x_, &mass_);  // at the converged state (the last iterate moved by dx)
    inertial_force_.noalias() = mass_ * a1_;  // a1_: the step's acceleration (swapped below)
  }
  system_->AcceptState(&x_);  // a rotation increment folded into the system's rotation
  // The accelerations of the last steps move back by one (a1_ becomes scratch).
  previous_a_[2].swap(previous_a_[1]);
  previous_a_[1].swap(previous_a_[0]);
  previous_a_[0].swap(a_);
  a_.swap(a1_);
  history_ = std::min(history_ + 1, static_cast<int>(previous_a_.size()));
  history_h_ = h;
  f_.swap(f1_);
  return stats;
}

void GeneralizedAlphaIntegrator::Predict(double h) {
  // The Newmark position of the step's acceleration extrapolated from the last steps, a cubic in
  // time through a1 = 4 a0 − 6 a₋₁ + 4 a₋₂ − a₋₃ when the last four were taken with this h (lower
  // orders with less history): x1 = x0 + h v0 + h² ((½ − β) a0 + β a1). Its error is O(h⁶ a⁽⁵⁾)
  // instead of the constant guess's O(h³ ȧ), and Newton starts within its tolerance on most steps
  // of a smooth run (a higher order gains nothing: the extrapolation's weights amplify the
  // accelerations' own Newton-tolerance noise, 1/(βh²) times the positions'). The converged x1
  // does not depend on the guess (beyond the tolerance).
  if (history_h_ != h) history_ = 0;
  const double beta = p_.beta, cv = h, ca = h * h * (0.5 - beta), cb = beta * h * h;
  const Eigen::Index n = x_.size();
  const double *x = x_.data(), *v = v_.data(), *a = a_.data();
  const double *a1 = previous_a_[0].data(), *a2 = previous_a_[1].data(), *a3 = previous_a_[2].data();
  double* x1 = x1_.data();
  for (Eigen::Index i = 0; i < n; ++i) {
    double guess = a[i];
    switch (history_) {
      case 3: guess = 4.0 * (a[i] + a2[i]) - 6.0 * a1[i] - a3[i]; break;
      case 2: guess = 3.0 * (a[i] - a1[i]) + a2[i]; break;
      case 1: guess = 2.0 * a[i] - a1[i]; break;
      default: break;
    }
    x1[i] = x[i] + cv * v[i] + ca * a[i] + cb * guess;
  }
}

// ---------------------------------------------------------------------------------------------

Rk4Integrator::Rk4Integrator(SecondOrderSystem* system) : system_(system) {
  CDPM_DEMAND(system_ != nullptr);
  const int n = system_->num_dofs();
  for (Eigen::VectorXd* vec :
       {&x_, &v_, &k1x_, &k1v_, &k2x_, &k2v_, &k3x_, &k3v_, &k4x_, &k4v_, &xs_, &vs_, &f_})
    vec->setZero(n);
  mass_ = system_->pattern();
  stiffness_ = mass_;
  mass_diagonal_.setZero(n);
  diagonal_index_.assign(n, -1);
  CDPM_DEMAND(mass_.isCompressed());
  for (int col = 0; col < mass_.outerSize(); ++col) {
    for (int e = mass_.outerIndexPtr()[col]; e < mass_.outerIndexPtr()[col + 1]; ++e) {
      if (mass_.innerIndexPtr()[e] == col) diagonal_index_[col] = e;
    }
  }
  for (Eigen::Index index : diagonal_index_) CDPM_DEMAND(index >= 0);
}

void Rk4Integrator::MassDiagonal() {
  const double* m = mass_.valuePtr();
  for (int i = 0; i < mass_diagonal_.size(); ++i) mass_diagonal_[i] = m[diagonal_index_[i]];
}

void Rk4Integrator::Initialize(double t, const Eigen::VectorXd& x, const Eigen::VectorXd& v) {
  CDPM_DEMAND(x.size() == x_.size() && v.size() == v_.size());
  t_ = t;
  x_ = x;
  v_ = v;
}

void Rk4Integrator::Acceleration(double t, const Eigen::VectorXd& x, const Eigen::VectorXd& v,
                                 Eigen::VectorXd* a) {
  system_->Evaluate(t, x, v, &f_, nullptr, nullptr);
  system_->Mass(t, &mass_);
  if (system_->mass_is_diagonal()) {
    MassDiagonal();
    *a = f_.cwiseQuotient(mass_diagonal_);
    return;
  }
  if (!mass_analysed_) {
    mass_solver_.analyzePattern(mass_);
    mass_analysed_ = true;
  }
  mass_solver_.factorize(mass_);
  CDPM_DEMAND(mass_solver_.info() == Eigen::Success);
  *a = mass_solver_.solve(f_);
}

IntegratorStats Rk4Integrator::Step(double h) {
  // y' = (v, M⁻¹ f): k_i = (velocity, acceleration) at the classical stages.
  Acceleration(t_, x_, v_, &k1v_);
  k1x_ = v_;
  xs_ = x_ + (0.5 * h) * k1x_;
  vs_ = v_ + (0.5 * h) * k1v_;
  Acceleration(t_ + 0.5 * h, xs_, vs_, &k2v_);
  k2x_ = vs_;
  xs_ = x_ + (0.5 * h) * k2x_;
  vs_ = v_ + (0.5 * h) * k2v_;
  Acceleration(t_ + 0.5 * h, xs_, vs_, &k3v_);
  k3x_ = vs_;
  xs_ = x_ + h * k3x_;
  vs_ = v_ + h * k3v_;
  Acceleration(t_ + h, xs_, vs_, &k4v_);
  k4x_ = vs_;
  x_ += (h / 6.0) * (k1x_ + 2.0 * k2x_ + 2.0 * k3x_ + k4x_);
  v_ += (h / 6.0) * (k1v_ + 2.0 * k2v_ + 2.0 * k3v_ + k4v_);
  t_ += h;
  IntegratorStats stats;
  stats.converged = x_.allFinite() && v_.allFinite();
  return stats;
}

double Rk4Integrator::MaxFrequencyBound() {
  system_->Evaluate(t_, x_, v_, &f_, &stiffness_, nullptr);
  system_->Mass(t_, &mass_);
  // Gershgorin on D^{-1/2} K D^{-1/2} (D = diag M): λ ≤ max_i Σ_j |K_ij| / sqrt(m_i m_j).
  MassDiagonal();
  const Eigen::VectorXd& d = mass_diagonal_;
  Eigen::VectorXd row_sum = Eigen::VectorXd::Zero(d.size());
  for (int col = 0; col < stiffness_.outerSize(); ++col) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(stiffness_, col); it; ++it) {
      row_sum[it.row()] += std::abs(it.value()) / std::sqrt(d[it.row()] * d[col]);
    }
  }
  return std::sqrt(row_sum.maxCoeff());
}

}  // namespace cdpm
