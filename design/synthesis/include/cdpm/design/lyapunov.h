#pragma once
// Continuous-time Lyapunov equations of a real stable matrix A (n × n):
//   observability form   Aᵀ P + P A + Q = 0,
//   controllability form A S + S Aᵀ + R = 0,
// with Q, R real symmetric n × n; the solutions are real symmetric (positive semidefinite when
// Q, R are and A is stable). Used by the min-vibration goal's H2 cost and its adjoint gradient
// (docs/synthesis.md, "The min-vibration goal").
//
// Method: balancing A = D A_b D⁻¹ (D diagonal, powers of 2, exact), then Bartels–Stewart on
// the complex Schur form A_b = U T Uᴴ (T upper triangular, U unitary,
// Eigen::ComplexSchur). Both forms reuse one factorisation: with X = Uᴴ P U the first becomes
// Tᴴ X + X T = −Uᴴ Q U, solved column by column by forward substitution with the lower
// triangular Tᴴ + t_jj I; the second likewise with T. Chosen over the eigendecomposition of A
// because it stays backward stable when A is close to defective (the closed loop's coalescing
// eigenvalues, which the optimiser visits). Cost: the Schur form ≈ 25 n³ flops once, then
// ≈ 4 n³ complex flops per solve (two transforms and the triangular sweep).
#include <Eigen/Core>
#include <Eigen/Eigenvalues>

namespace cdpm {

class LyapunovSolver final {
 public:
  // Factorises A (square, finite). ok() is false if the Schur decomposition failed.
  explicit LyapunovSolver(const Eigen::Ref<const Eigen::MatrixXd>& a);

  bool ok() const { return ok_; }
  int size() const { return static_cast<int>(schur_.matrixT().rows()); }
  // The eigenvalues of A, the diagonal of T (n).
  Eigen::VectorXcd eigenvalues() const { return schur_.matrixT().diagonal(); }

  // The solution P of Aᵀ P + P A + Q = 0 (Q: n × n symmetric), written to *p (n × n, symmetrised).
  // Returns false (and leaves *p unspecified) if the equation is singular or nearly so:
  // λ_i + conj(λ_j) = 0 for two eigenvalues of A (e.g. one on the imaginary axis).
  bool SolveObservability(const Eigen::Ref<const Eigen::MatrixXd>& q, Eigen::MatrixXd* p) const;
  // The solution S of A S + S Aᵀ + R = 0 (R: n × n symmetric), as above.
  bool SolveControllability(const Eigen::Ref<const Eigen::MatrixXd>& r, Eigen::MatrixXd* s) const;

 private:
  // Solves Tᴴ X + X T = −C (transposed = false) or T X + X Tᴴ = −C (true) for X, in place in *c.
  bool SolveTriangular(Eigen::MatrixXcd* c, bool transposed) const;

  Eigen::VectorXd scale_;  // D
  Eigen::ComplexSchur<Eigen::MatrixXd> schur_;
  bool ok_ = false;
};

// Residual ‖Aᵀ P + P A + Q‖_F / (2 ‖A‖_F ‖P‖_F + ‖Q‖_F), the backward error of a solution.
double LyapunovResidual(const Eigen::Ref<const Eigen::MatrixXd>& a,
                        const Eigen::Ref<const Eigen::MatrixXd>& p,
                        const Eigen::Ref<const Eigen::MatrixXd>& q);

}  // namespace cdpm
