#pragma once
// Time integration of a second-order system  M(t) ẍ = f(t, x, ẋ)  (n dofs), used by the
// simulation (simulation.h) and testable on any small system.
//  - GeneralizedAlphaIntegrator: implicit, Chung & Hulbert, "A time integration algorithm for
//    structural dynamics with improved numerical dissipation: the generalized-α method",
//    J. Appl. Mech. 60 (1993) 371–375. Parameters from the spectral radius at infinity ρ∞;
//    modified Newton iterations on the sparse tangent (pattern analysed once, LevelOrderedLdlt),
//    started from the acceleration extrapolated from the last steps. On a system with a rotation
//    (SecondOrderSystem::AcceptState) the same scheme is the Lie-group one of the rotation
//    increment: R1 = exp([Δθ]×) R0, Δθ = h ω0 + h² ((½ − β) α0 + β α1) with ω, α in the world
//    frame (the spatial form of Simo & Vu-Quoc's Newmark update, Int. J. Numer. Meth. Eng. 26
//    (1988) 2305; second order like the vector-space scheme: Ω(h) = hω + h²ω̇/2 + O(h³) by the
//    Magnus expansion), R staying on SO(3) to round-off.
//  - Rk4Integrator: explicit classical Runge–Kutta on (x, ẋ), for cross-checking.
// Both step without heap allocation after construction (workspaces sized from the system),
// except inside Eigen's sparse factorisation (one small index array per factorisation).
#include <Eigen/Core>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <array>
#include <vector>

#include "cdpm/design/level_ordered_ldlt.h"

namespace cdpm {

// M(t) ẍ = f(t, x, ẋ). f holds every force (internal, external, damping).
// Tangents K = −∂f/∂x and C = −∂f/∂ẋ and the mass M share one fixed sparsity pattern
// (compressed, both triangles, symmetric values), given by pattern().
class SecondOrderSystem {
 public:
  virtual ~SecondOrderSystem() = default;
  virtual int num_dofs() const = 0;
  // n × n; its structure never changes. Evaluate/Mass write values into matrices of this shape.
  virtual const Eigen::SparseMatrix<double>& pattern() const = 0;
  // f: n [N]. stiffness, damping: nullptr or a copy of pattern() whose values are overwritten
  // with K and C (the system may write C only if has_damping()).
  virtual void Evaluate(double t, const Eigen::VectorXd& x, const Eigen::VectorXd& v,
                        Eigen::VectorXd* f, Eigen::SparseMatrix<double>* stiffness,
                        Eigen::SparseMatrix<double>* damping) = 0;
  // mass: a copy of pattern(), values overwritten with M(t) (symmetric positive definite).
  virtual void Mass(double t, Eigen::SparseMatrix<double>* mass) = 0;
  virtual bool has_damping() const = 0;
  virtual bool mass_is_diagonal() const = 0;  // lets the explicit integrator skip a factorisation

  // A configuration that is not a vector space (a rigid platform's rotation on SO(3)): the system
  // keeps the rotation of the last accepted state itself, and x holds for it the increment since
  // that state (zero at the start of a step), so the integrator's x1 − x0 is the increment
  // exactly. AcceptState(x) folds the increment of an accepted x into the system's rotation and
  // zeroes it in *x. The mass may then depend on the configuration: MassAt(t, x) is called at
  // every Newton iterate. The defaults are a vector space (x is the configuration) whose mass
  // depends on t only.
  virtual bool mass_depends_on_state() const { return false; }
  virtual void MassAt(double t, const Eigen::VectorXd& /*x*/, Eigen::SparseMatrix<double>* mass) {
    Mass(t, mass);
  }
  virtual void AcceptState(Eigen::VectorXd* /*x*/) {}
};

// Chung–Hulbert parameters from ρ∞ ∈ [0, 1]:
//   α_m = (2ρ∞ − 1)/(ρ∞ + 1), α_f = ρ∞/(ρ∞ + 1), γ = 1/2 − α_m + α_f, β = (1 − α_m + α_f)²/4.
// (ρ∞ = 1: the trapezoidal rule, no numerical damping.)
struct GeneralizedAlphaParameters {
  double alpha_m = 0, alpha_f = 0, gamma = 0, beta = 0;
  static GeneralizedAlphaParameters FromRhoInf(double rho_inf);
};

// Closed-form accuracy of generalised-α on the undamped linear oscillator ẍ + ω² x = 0 with
// step h (Ω = ωh), from the eigenvalues of its 3 × 3 amplification matrix (Chung & Hulbert §3):
// the principal pair λ = exp(Ω(−ξ̄ ± i·sqrt(1 − ξ̄²))·ω̄/ω).
struct OscillatorAccuracy {
  double spectral_radius = 0;  // max |eigenvalue| of the amplification matrix
  double period_ratio = 0;     // T̄ / T − 1 (relative period elongation)
  double damping_ratio = 0;    // ξ̄, the algorithmic damping ratio
};
OscillatorAccuracy GeneralizedAlphaAccuracy(double rho_inf, double omega_h);

struct IntegratorStats {
  int iterations = 0;     // Newton iterations of the last step (0 for RK4)
  int factorizations = 0; // Jacobian factorisations of the last step (modified Newton)
  bool converged = true;  // false: Newton did not reach the tolerance; the generalised-α state
                          // is then left at the start of the step (retry with smaller steps)
  double correction = 0;  // last max |Δx| [m]
};

class GeneralizedAlphaIntegrator final {
 public:
  // system: not owned, outlives the integrator. tolerance: on max |Newton correction| of x.
  GeneralizedAlphaIntegrator(SecondOrderSystem* system, double rho_inf, int max_iterations,
                             double tolerance);

  // Sets the state at time t and the consistent acceleration a = M⁻¹ f.
  void Initialize(double t, const Eigen::VectorXd& x, const Eigen::VectorXd& v);
  // Re-evaluates the stored force at the current state (call after the system's forcing jumped
  // at the current time, e.g. a held length command changed discontinuously).
  void RefreshForce();
  // Advances by h [s]. Allocation-free.
  IntegratorStats Step(double h);

  double time() const { return t_; }
  const Eigen::VectorXd& x() const { return x_; }
  const Eigen::VectorXd& v() const { return v_; }
  const Eigen::VectorXd& a() const { return a_; }
  const GeneralizedAlphaParameters& parameters() const { return p_; }

 private:
  SecondOrderSystem* system_;
  GeneralizedAlphaParameters p_;
  int max_iterations_;
  double tolerance_;
  double t_ = 0;
  Eigen::VectorXd x_, v_, a_, f_;                     // state and force at t_
  // The accelerations at the three steps before t_ (latest first), for the predictor; the first
  // history_ of them are valid (taken with steps of history_h_).
  std::array<Eigen::VectorXd, 3> previous_a_;
  int history_ = 0;
  double history_h_ = 0.0;
  Eigen::VectorXd x1_, v1_, a1_, f1_, residual_, dx_, inertia_;  // the step's iterate
  Eigen::VectorXd inertial_force_;  // M(x_) a_ (SecondOrderSystem::mass_depends_on_state only)
  Eigen::SparseMatrix<double> mass_, stiffness_, damping_, jacobian_;
  LevelOrderedLdlt solver_;  // of the Jacobian (the pattern's natural order has no fill-in)
  bool factorized_ = false;      // solver_ holds a usable Jacobian
  double factorized_c_m_ = 0.0;  // its mass coefficient (depends on h)
  // With a diagonal mass: the position of each diagonal entry in mass_'s values (empty: not
  // diagonal), for the one-pass residual.
  std::vector<Eigen::Index> mass_diagonal_index_;
  void Predict(double h);         // x1_: the step's first iterate
  void NewmarkIterate(double h);  // a1_, v1_ from x1_ (Newmark, the step's predictors)
  void NegativeResidual();        // residual_ = −R at the iterate (f1_, a1_)
};

class Rk4Integrator final {
 public:
  explicit Rk4Integrator(SecondOrderSystem* system);
  void Initialize(double t, const Eigen::VectorXd& x, const Eigen::VectorXd& v);
  IntegratorStats Step(double h);  // allocation-free

  double time() const { return t_; }
  const Eigen::VectorXd& x() const { return x_; }
  const Eigen::VectorXd& v() const { return v_; }

  // A Gershgorin upper bound of the highest circular frequency sqrt(λ_max(M⁻¹K)) at the current
  // state [rad/s] (lumped mass; for a non-diagonal mass, row sums of |M⁻¹K| via the diagonal
  // of M, still an estimate). RK4 is stable for ω h < 2.78.
  double MaxFrequencyBound();

 private:
  void Acceleration(double t, const Eigen::VectorXd& x, const Eigen::VectorXd& v,
                    Eigen::VectorXd* a);
  void MassDiagonal();  // mass_'s diagonal into mass_diagonal_
  SecondOrderSystem* system_;
  double t_ = 0;
  Eigen::VectorXd x_, v_;
  Eigen::VectorXd k1x_, k1v_, k2x_, k2v_, k3x_, k3v_, k4x_, k4v_, xs_, vs_, f_;
  Eigen::SparseMatrix<double> mass_, stiffness_;
  Eigen::VectorXd mass_diagonal_;
  std::vector<Eigen::Index> diagonal_index_;  // position of each diagonal entry in valuePtr()
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> mass_solver_;
  bool mass_analysed_ = false;
};

}  // namespace cdpm
