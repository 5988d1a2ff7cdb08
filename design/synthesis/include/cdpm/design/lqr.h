#pragma once
// Continuous-time linear-quadratic regulator (docs/model.md §11, "what winch control can reach"):
// the full-state feedback u = −K s that minimises
//   J = ∫₀^∞ (sᵀ Q s + uᵀ R u) dt   for   ṡ = A s + B u,
// K = R⁻¹ Bᵀ P with P the stabilising solution of the continuous algebraic Riccati equation
//   Aᵀ P + P A − P B R⁻¹ Bᵀ P + Q = 0,
// so that J = s₀ᵀ P s₀ from s(0) = s₀. It is the reference a static output feedback of the same
// actuators is measured against: nothing the winches do through any sensor can do better.
#include <string>

#include <Eigen/Core>

namespace cdpm {

enum class LqrStatus {
  kSolved,            // stabilising solution found; A − B K strictly stable
  kNoStabilizingSolution,  // the Hamiltonian has eigenvalues on (or numerically at) the imaginary
                           // axis: (A, B) not stabilisable or (Q, A) not detectable there
  kInaccurate,        // a solution was formed but its residual or the closed loop fails the checks
};

const char* LqrStatusName(LqrStatus status);  // "solved", "no-stabilizing-solution", "inaccurate"

struct LqrSolution {
  LqrStatus status = LqrStatus::kNoStabilizingSolution;
  std::string message;  // what failed, in words; empty when solved
  Eigen::MatrixXd P;    // n × n, symmetric positive semidefinite [cost per unit of s², s]
  Eigen::MatrixXd K;    // m × n, u = −K s
  // ‖Aᵀ P + P A − P B R⁻¹ Bᵀ P + Q‖_F / (2‖Aᵀ P‖_F + ‖P B R⁻¹ Bᵀ P‖_F + ‖Q‖_F): the Riccati
  // residual relative to the size of its terms.
  double relative_residual = 0.0;
  double closed_loop_abscissa = 0.0;  // max Re λ(A − B K) [1/s]

  bool solved() const { return status == LqrStatus::kSolved; }
};

// Solves the CARE by the stable invariant subspace of the Hamiltonian
//   H = [[A, −B R⁻¹ Bᵀ], [−Q, −Aᵀ]]
// (Laub's method): a complex Schur form of H, diagonally balanced by a symplectic similarity, is
// reordered by unitary swaps of neighbouring diagonal entries so that the n eigenvalues with
// Re λ < 0 come first; with [U₁; U₂] the first n Schur vectors, P = U₂ U₁⁻¹ (symmetrised, real
// part). It requires exactly n Hamiltonian eigenvalues with Re λ < −axis_tolerance·‖H‖, i.e.
// (A, B) stabilisable and (Q, A) detectable; otherwise status kNoStabilizingSolution.
// A: n × n, B: n × m, Q: n × n symmetric positive semidefinite, R: m × m symmetric positive
// definite. Throws InputError for mismatched sizes, non-finite entries, a non-symmetric Q or R, or
// an R that is not positive definite. Cost: one complex Schur decomposition of size 2n, O(n³)
// (a fraction of a second for the paper case's 106 states).
LqrSolution SolveLqr(const Eigen::Ref<const Eigen::MatrixXd>& A, const Eigen::Ref<const Eigen::MatrixXd>& B,
                     const Eigen::Ref<const Eigen::MatrixXd>& Q, const Eigen::Ref<const Eigen::MatrixXd>& R,
                     double axis_tolerance = 1e-13);

}  // namespace cdpm
