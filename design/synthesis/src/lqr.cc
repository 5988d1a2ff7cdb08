#include "cdpm/design/lqr.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <sstream>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "cdpm/runtime/input_error.h"

namespace cdpm {
namespace detail {
namespace {

using Complex = std::complex<double>;

// Parlett–Reinsch balancing of A by powers of two: s such that diag(s)⁻¹ A diag(s) has
// comparable row and column norms. Applied to the Hamiltonian as diag(s⁻¹, s) (symplectic).
Eigen::VectorXd BalanceScaling(const Eigen::MatrixXd& A) {
  const int n = static_cast<int>(A.rows());
  Eigen::VectorXd s = Eigen::VectorXd::Ones(n);
  Eigen::MatrixXd a = A.cwiseAbs();
  for (int sweep = 0; sweep < 50; ++sweep) {
    bool changed = false;
    for (int i = 0; i < n; ++i) {
      const double c = a.col(i).sum() - a(i, i), r = a.row(i).sum() - a(i, i);
      if (c == 0.0 || r == 0.0) continue;
      double f = 1.0;
      const double g = r / 2.0, h = r * 2.0;
      double cc = c;
      while (cc < g) f *= 2.0, cc *= 4.0;
      while (cc >= h) f /= 2.0, cc /= 4.0;
      // Accept only when it reduces the row + column norm noticeably (LAPACK's 0.95).
      if ((c * f + r / f) < 0.95 * (c + r)) {
        s(i) *= f;
        a.col(i) *= f;
        a.row(i) /= f;
        changed = true;
      }
    }
    if (!changed) break;
  }
  return s;
}

// Swaps the neighbouring diagonal entries k, k+1 of the upper triangular T by a unitary rotation
// G (T ← Gᴴ T G, U ← U G): G's first column is the eigenvector of the 2 × 2 block for T(k+1,k+1).
void SwapDiagonal(Eigen::MatrixXcd* T, Eigen::MatrixXcd* U, int k) {
  const Complex a = (*T)(k, k), b = (*T)(k + 1, k + 1), t = (*T)(k, k + 1);
  Complex c1 = t, c2 = b - a;
  const double norm = std::hypot(std::abs(c1), std::abs(c2));
  if (norm == 0.0) return;  // equal eigenvalues with no coupling: nothing to swap
  c1 /= norm;
  c2 /= norm;
  const int n = static_cast<int>(T->rows());
  for (int j = 0; j < n; ++j) {  // rows k, k+1 ← Gᴴ [row k; row k+1]
    const Complex x = (*T)(k, j), y = (*T)(k + 1, j);
    (*T)(k, j) = std::conj(c1) * x + std::conj(c2) * y;
    (*T)(k + 1, j) = -c2 * x + c1 * y;
  }
  auto rotate_columns = [&](Eigen::MatrixXcd* m) {  // columns k, k+1 ← [col k, col k+1] G
    for (int i = 0; i < m->rows(); ++i) {
      const Complex x = (*m)(i, k), y = (*m)(i, k + 1);
      (*m)(i, k) = x * c1 + y * c2;
      (*m)(i, k + 1) = -x * std::conj(c2) + y * std::conj(c1);
    }
  };
  rotate_columns(T);
  rotate_columns(U);
  (*T)(k + 1, k) = 0.0;
  (*T)(k, k) = b;
  (*T)(k + 1, k + 1) = a;
}

void CheckFinite(const Eigen::Ref<const Eigen::MatrixXd>& m, const char* name) {
  if (!m.allFinite()) throw InputError(std::string("lqr.") + name + ": an entry is not a finite number");
}

void CheckSymmetric(const Eigen::Ref<const Eigen::MatrixXd>& m, const char* name) {
  const double scale = std::max(m.cwiseAbs().maxCoeff(), 1e-300);
  if ((m - m.transpose()).cwiseAbs().maxCoeff() > 1e-10 * scale) {
    throw InputError(std::string("lqr.") + name + ": must be symmetric");
  }
}

}  // namespace
}  // namespace detail

const char* LqrStatusName(LqrStatus status) {
  switch (status) {
    case LqrStatus::kSolved: return "solved";
    case LqrStatus::kNoStabilizingSolution: return "no-stabilizing-solution";
    case LqrStatus::kInaccurate: return "inaccurate";
  }
  return "?";
}

LqrSolution SolveLqr(const Eigen::Ref<const Eigen::MatrixXd>& A, const Eigen::Ref<const Eigen::MatrixXd>& B,
                     const Eigen::Ref<const Eigen::MatrixXd>& Q, const Eigen::Ref<const Eigen::MatrixXd>& R,
                     double axis_tolerance) {
  using detail::Complex;
  const int n = static_cast<int>(A.rows()), m = static_cast<int>(B.cols());
  auto size_error = [](const std::string& what) { throw InputError("lqr." + what); };
  if (A.cols() != n || n == 0) size_error("A: must be square and non-empty");
  if (B.rows() != n || m == 0) size_error("B: expected " + std::to_string(n) + " rows and at least one column");
  if (Q.rows() != n || Q.cols() != n) size_error("Q: expected " + std::to_string(n) + " × " + std::to_string(n));
  if (R.rows() != m || R.cols() != m) size_error("R: expected " + std::to_string(m) + " × " + std::to_string(m));
  detail::CheckFinite(A, "A");
  detail::CheckFinite(B, "B");
  detail::CheckFinite(Q, "Q");
  detail::CheckFinite(R, "R");
  detail::CheckSymmetric(Q, "Q");
  detail::CheckSymmetric(R, "R");
  const Eigen::MatrixXd R_sym = 0.5 * (R + R.transpose());
  const Eigen::LLT<Eigen::MatrixXd> r_llt(R_sym);
  if (r_llt.info() != Eigen::Success) throw InputError("lqr.R: must be positive definite");

  // Balanced coordinates s = S s̃: Ã = S⁻¹ A S, B̃ = S⁻¹ B, Q̃ = S Q S, P = S⁻¹ P̃ S⁻¹.
  const Eigen::VectorXd S = detail::BalanceScaling(A);
  const Eigen::VectorXd S_inv = S.cwiseInverse();
  const Eigen::MatrixXd A_b = S_inv.asDiagonal() * A * S.asDiagonal();
  const Eigen::MatrixXd B_b = S_inv.asDiagonal() * B;
  Eigen::MatrixXd Q_b = S.asDiagonal() * (0.5 * (Q + Q.transpose())) * S.asDiagonal();
  Eigen::MatrixXd G_b = B_b * r_llt.solve(B_b.transpose());
  G_b = (0.5 * (G_b + G_b.transpose())).eval();  // eval: transpose aliasing
  // (Q, R) → (c Q, c R) leaves K unchanged and scales P by c: equalise ‖Q‖ and ‖B R⁻¹ Bᵀ‖.
  const double q_norm = Q_b.norm(), g_norm = G_b.norm();
  const double c = (q_norm > 0.0 && g_norm > 0.0) ? std::sqrt(g_norm / q_norm) : 1.0;
  Q_b *= c;
  G_b /= c;

  Eigen::MatrixXd H(2 * n, 2 * n);
  H << A_b, -G_b, -Q_b, -A_b.transpose();
  const double h_norm = H.cwiseAbs().colwise().sum().maxCoeff();

  LqrSolution solution;
  Eigen::ComplexSchur<Eigen::MatrixXcd> schur(H.cast<Complex>(), /*computeU=*/true);
  if (schur.info() != Eigen::Success) {
    solution.status = LqrStatus::kInaccurate;
    solution.message = "the Schur decomposition of the Hamiltonian did not converge";
    return solution;
  }
  Eigen::MatrixXcd T = schur.matrixT();
  Eigen::MatrixXcd U = schur.matrixU();
  const double threshold = axis_tolerance * h_norm;
  int stable = 0, on_axis = 0;
  for (int j = 0; j < 2 * n; ++j) {
    const double re = T(j, j).real();
    if (re < -threshold) {
      for (int k = j - 1; k >= stable; --k) detail::SwapDiagonal(&T, &U, k);  // bubble it to `stable`
      ++stable;
    } else if (re <= threshold) {
      ++on_axis;
    }
  }
  if (stable != n || on_axis > 0) {
    std::ostringstream out;
    out << "the Hamiltonian has " << stable << " stable eigenvalues of " << n << " needed and " << on_axis
        << " within " << threshold << " 1/s of the imaginary axis: (A, B) is not stabilisable or "
        << "(Q, A) not detectable";
    solution.status = LqrStatus::kNoStabilizingSolution;
    solution.message = out.str();
    return solution;
  }
  const Eigen::MatrixXcd U1 = U.topLeftCorner(n, n), U2 = U.bottomLeftCorner(n, n);
  // P̃ = U₂ U₁⁻¹  ⇔  U₁ᵀ P̃ᵀ = U₂ᵀ.
  const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(U1.transpose());
  const Eigen::MatrixXcd P_c = lu.solve(U2.transpose()).transpose();
  Eigen::MatrixXd P_b = P_c.real();
  P_b = (0.5 * (P_b + P_b.transpose()) / c).eval();
  solution.P = S_inv.asDiagonal() * P_b * S_inv.asDiagonal();
  solution.P = (0.5 * (solution.P + solution.P.transpose())).eval();
  solution.K = r_llt.solve(B.transpose() * solution.P);

  const Eigen::MatrixXd AtP = A.transpose() * solution.P;
  const Eigen::MatrixXd PGP = solution.P * B * solution.K;
  const Eigen::MatrixXd residual = AtP + AtP.transpose() - PGP + Q;
  const double scale = 2.0 * AtP.norm() + PGP.norm() + Q.norm();
  solution.relative_residual = scale > 0.0 ? residual.norm() / scale : residual.norm();
  const Eigen::MatrixXd A_cl = A - B * solution.K;
  const Eigen::EigenSolver<Eigen::MatrixXd> eig(A_cl, /*computeEigenvectors=*/false);
  solution.closed_loop_abscissa = eig.info() == Eigen::Success ? eig.eigenvalues().real().maxCoeff() : NAN;
  if (!(solution.relative_residual <= 1e-8) || !(solution.closed_loop_abscissa < 0.0)) {
    std::ostringstream out;
    out << "Riccati relative residual " << solution.relative_residual << ", closed-loop abscissa "
        << solution.closed_loop_abscissa << " 1/s (need <= 1e-8 and < 0)";
    solution.status = LqrStatus::kInaccurate;
    solution.message = out.str();
    return solution;
  }
  solution.status = LqrStatus::kSolved;
  return solution;
}

}  // namespace cdpm
