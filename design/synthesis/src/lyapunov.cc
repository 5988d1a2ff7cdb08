#include "cdpm/design/lyapunov.h"

#include <cmath>
#include <complex>

#include "cdpm/runtime/demand.h"
#include "matrix_balancing.h"

namespace cdpm {
namespace {

// A pivot λ_i + conj(λ_j) smaller than this times ‖T‖ makes the equation numerically singular.
constexpr double kSingularRelative = 1e-14;

}  // namespace

LyapunovSolver::LyapunovSolver(const Eigen::Ref<const Eigen::MatrixXd>& a) {
  CDPM_DEMAND(a.rows() == a.cols());
  if (!a.allFinite()) return;
  Eigen::MatrixXd balanced = a;
  detail::Balance(&balanced, &scale_);
  schur_.compute(balanced, /*computeU=*/true);
  ok_ = schur_.info() == Eigen::Success;
}

bool LyapunovSolver::SolveTriangular(Eigen::MatrixXcd* c, bool transposed) const {
  const Eigen::MatrixXcd& t = schur_.matrixT();
  const int n = static_cast<int>(t.rows());
  const double tiny = kSingularRelative * std::max(t.norm(), 1e-300);
  Eigen::MatrixXcd& x = *c;  // overwritten column by column with the solution
  if (!transposed) {
    // Tᴴ X + X T = −C: column j, (Tᴴ + t_jj I) x_j = −c_j − Σ_{k<j} x_k t_kj; Tᴴ lower triangular.
    for (int j = 0; j < n; ++j) {
      Eigen::VectorXcd rhs = -x.col(j);
      if (j > 0) rhs.noalias() -= x.leftCols(j) * t.col(j).head(j);
      const std::complex<double> shift = t(j, j);
      for (int i = 0; i < n; ++i) {
        // (Tᴴ)(i, m) = conj(t(m, i)), nonzero for m <= i.
        std::complex<double> s = rhs(i);
        for (int m = 0; m < i; ++m) s -= std::conj(t(m, i)) * rhs(m);
        const std::complex<double> pivot = std::conj(t(i, i)) + shift;
        if (!(std::abs(pivot) > tiny)) return false;
        rhs(i) = s / pivot;
      }
      x.col(j) = rhs;
    }
  } else {
    // T X + X Tᴴ = −C: column j, (T + conj(t_jj) I) x_j = −c_j − Σ_{k>j} x_k conj(t_jk).
    for (int j = n - 1; j >= 0; --j) {
      Eigen::VectorXcd rhs = -x.col(j);
      const int after = n - 1 - j;
      if (after > 0) rhs.noalias() -= x.rightCols(after) * t.row(j).tail(after).adjoint();
      const std::complex<double> shift = std::conj(t(j, j));
      for (int i = n - 1; i >= 0; --i) {
        std::complex<double> s = rhs(i);
        for (int m = i + 1; m < n; ++m) s -= t(i, m) * rhs(m);
        const std::complex<double> pivot = t(i, i) + shift;
        if (!(std::abs(pivot) > tiny)) return false;
        rhs(i) = s / pivot;
      }
      x.col(j) = rhs;
    }
  }
  return x.allFinite();
}

bool LyapunovSolver::SolveObservability(const Eigen::Ref<const Eigen::MatrixXd>& q,
                                        Eigen::MatrixXd* p) const {
  CDPM_DEMAND(ok_ && q.rows() == size() && q.cols() == size());
  const Eigen::MatrixXcd& u = schur_.matrixU();
  // A = D A_b D⁻¹, A_b = U T Uᴴ; P = D⁻¹ P_b D⁻¹ with A_bᵀ P_b + P_b A_b + D Q D = 0, and
  // P_b = U X Uᴴ: Tᴴ X + X T + Uᴴ D Q D U = 0.
  const Eigen::MatrixXd q_b = scale_.asDiagonal() * q * scale_.asDiagonal();
  Eigen::MatrixXcd c = u.adjoint() * q_b.cast<std::complex<double>>() * u;
  if (!SolveTriangular(&c, /*transposed=*/false)) return false;
  const Eigen::VectorXd inverse = scale_.cwiseInverse();
  const Eigen::MatrixXd solution =
      inverse.asDiagonal() * (u * c * u.adjoint()).real() * inverse.asDiagonal();
  *p = 0.5 * (solution + solution.transpose());
  return true;
}

bool LyapunovSolver::SolveControllability(const Eigen::Ref<const Eigen::MatrixXd>& r,
                                          Eigen::MatrixXd* s) const {
  CDPM_DEMAND(ok_ && r.rows() == size() && r.cols() == size());
  const Eigen::MatrixXcd& u = schur_.matrixU();
  // S = D S_b D with A_b S_b + S_b A_bᵀ + D⁻¹ R D⁻¹ = 0; A_bᵀ = A_bᴴ = U Tᴴ Uᴴ, S_b = U Y Uᴴ:
  // T Y + Y Tᴴ + Uᴴ D⁻¹ R D⁻¹ U = 0.
  const Eigen::VectorXd inverse = scale_.cwiseInverse();
  const Eigen::MatrixXd r_b = inverse.asDiagonal() * r * inverse.asDiagonal();
  Eigen::MatrixXcd c = u.adjoint() * r_b.cast<std::complex<double>>() * u;
  if (!SolveTriangular(&c, /*transposed=*/true)) return false;
  const Eigen::MatrixXd solution =
      scale_.asDiagonal() * (u * c * u.adjoint()).real() * scale_.asDiagonal();
  *s = 0.5 * (solution + solution.transpose());
  return true;
}

double LyapunovResidual(const Eigen::Ref<const Eigen::MatrixXd>& a,
                        const Eigen::Ref<const Eigen::MatrixXd>& p,
                        const Eigen::Ref<const Eigen::MatrixXd>& q) {
  const double scale = 2.0 * a.norm() * p.norm() + q.norm();
  const double residual = (a.transpose() * p + p * a + q).norm();
  return scale > 0.0 ? residual / scale : residual;
}

}  // namespace cdpm
