#include "spectrum.h"

#include <algorithm>
#include <cmath>
#include <limits>

#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include "cdpm/design/ee_participation.h"
#include "cdpm/design/same_bits.h"
#include "cdpm/runtime/demand.h"
#include "matrix_balancing.h"

namespace cdpm::detail {

double ModeParticipation(const LinearModel& model, const Eigen::Ref<const Eigen::VectorXcd>& displacement,
                         double winch_norm) {
  if (displacement.norm() <= 1e-9 * winch_norm) return 0.0;
  return EeParticipation(model, displacement);
}

int DisplacementColumns(const Eigen::MatrixXd& displacement) {
  const int cols = static_cast<int>(displacement.cols());
  // Eigen 3.4's column-major matrix-vector product sums the columns in order in one block below
  // 128 columns, so trailing zero columns add exact zeros there: dropping them keeps every bit
  // (tests/synthesis/spectrum_kernels_test.cc). At or above 128 columns it sums in blocks: keep them all.
  if (cols >= 128) return cols;
  int used = cols;
  while (used > 0 && (displacement.col(used - 1).array() == 0.0).all()) --used;
  return used;
}

Eigen::MatrixXcd SolveTransposed(const Eigen::MatrixXcd& a, const Eigen::MatrixXcd& b) {
  // PartialPivLU::compute and _solve_impl_transposed, step for step, less the matrix's L1 norm
  // (for rcond(), unused here: n² complex magnitudes, ≈ 1/3 of the factorisation's time at the
  // reduced models' 60–90 states).
  Eigen::MatrixXcd lu = a;
  Eigen::Transpositions<Eigen::Dynamic, Eigen::Dynamic, int> transpositions(a.rows());
  int num_transpositions = 0;
  Eigen::internal::partial_lu_inplace(lu, transpositions, num_transpositions);
  Eigen::MatrixXcd x = lu.triangularView<Eigen::Upper>().transpose().solve(b);
  lu.triangularView<Eigen::UnitLower>().transpose().solveInPlace(x);
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> p;
  p = transpositions;
  return p.transpose() * x;
}

// Eigen's real-by-complex gemv sums each of the real and imaginary parts in column order (from
// 128 columns on, in blocks of 16 or 4 columns whose sums are added up), then adds the sum to a
// zeroed result; its final product by α = 1 + 0i changes no finite value. Done here in real
// arithmetic.
void ProductWithComplex(const Eigen::MatrixXd& P, Eigen::Index cols,
                        const std::complex<double>* v, Eigen::VectorXcd* out) {
  const Eigen::Index rows = P.rows();
  const Eigen::Index block =
      cols < 128 ? cols : (rows * Eigen::Index(sizeof(double)) < 32000 ? 16 : 4);
  out->resize(rows);
  double* result = reinterpret_cast<double*>(out->data());  // re, im interleaved
  Eigen::Index r = 0;
#ifdef __SSE2__
  // Two rows per register, four rows at a time: the sums stay in registers.
  for (; r + 4 <= rows; r += 4) {
    __m128d total_re0 = _mm_setzero_pd(), total_re1 = _mm_setzero_pd();
    __m128d total_im0 = _mm_setzero_pd(), total_im1 = _mm_setzero_pd();
    for (Eigen::Index j2 = 0; j2 < cols; j2 += block) {
      const Eigen::Index jend = std::min(j2 + block, cols);
      __m128d re0 = _mm_setzero_pd(), re1 = _mm_setzero_pd();
      __m128d im0 = _mm_setzero_pd(), im1 = _mm_setzero_pd();
      for (Eigen::Index j = j2; j < jend; ++j) {
        const double* p = P.data() + j * rows + r;
        const __m128d vre = _mm_set1_pd(v[j].real()), vim = _mm_set1_pd(v[j].imag());
        const __m128d p0 = _mm_loadu_pd(p), p1 = _mm_loadu_pd(p + 2);
        re0 = _mm_add_pd(_mm_mul_pd(p0, vre), re0);
        re1 = _mm_add_pd(_mm_mul_pd(p1, vre), re1);
        im0 = _mm_add_pd(_mm_mul_pd(p0, vim), im0);
        im1 = _mm_add_pd(_mm_mul_pd(p1, vim), im1);
      }
      total_re0 = _mm_add_pd(re0, total_re0);
      total_re1 = _mm_add_pd(re1, total_re1);
      total_im0 = _mm_add_pd(im0, total_im0);
      total_im1 = _mm_add_pd(im1, total_im1);
    }
    _mm_storeu_pd(result + 2 * r, _mm_unpacklo_pd(total_re0, total_im0));
    _mm_storeu_pd(result + 2 * r + 2, _mm_unpackhi_pd(total_re0, total_im0));
    _mm_storeu_pd(result + 2 * r + 4, _mm_unpacklo_pd(total_re1, total_im1));
    _mm_storeu_pd(result + 2 * r + 6, _mm_unpackhi_pd(total_re1, total_im1));
  }
#endif
  for (; r < rows; ++r) {
    double total_re = 0.0, total_im = 0.0;
    for (Eigen::Index j2 = 0; j2 < cols; j2 += block) {
      const Eigen::Index jend = std::min(j2 + block, cols);
      double re = 0.0, im = 0.0;
      for (Eigen::Index j = j2; j < jend; ++j) {
        const double p = P(r, j);
        re = p * v[j].real() + re;
        im = p * v[j].imag() + im;
      }
      total_re = re + total_re;
      total_im = im + total_im;
    }
    (*out)(r) = std::complex<double>(total_re, total_im);
  }
}

Spectrum::Spectrum(const LinearModel& model, FirstOrderPlant plant, const ActuatorModel& actuator)
    : model_(model), plant_(std::move(plant)), actuator_(actuator) {
  rows_ = CommandRowsOf(plant_, actuator_);
  num_states_ = ClosedLoopStateCount(0, plant_.num_cables(), actuator_) + plant_.num_states();
  displacement_cols_ = DisplacementColumns(plant_.displacement);
}

bool Spectrum::Decompose(const Eigen::MatrixXd& K_T, const Eigen::VectorXd& K_L) {
  if (decomposed_ && SameBits(K_T, K_T_) && SameBits(K_L, K_L_)) return true;
  ++decompositions_;
  decomposed_ = false;
  K_T_ = K_T;
  K_L_ = K_L;
  if (!AssembleClosedLoop(plant_, actuator_, K_T, K_L, &a_cl_)) return false;
  if (!a_cl_.allFinite()) return false;
  Balance(&a_cl_, &balance_);
  if (!solver_.Compute(a_cl_, /*compute_vectors=*/true)) return false;
  vectors_ = balance_.asDiagonal() * solver_.eigenvectors();  // of the unbalanced A_cl
  const Eigen::VectorXcd& lambda = solver_.eigenvalues();
  modes_.clear();
  spectral_abscissa_ = -std::numeric_limits<double>::infinity();
  for (int k = 0; k < lambda.size(); ++k) {
    spectral_abscissa_ = std::max(spectral_abscissa_, lambda(k).real());
    if (lambda(k).imag() < 0.0) continue;
    SpectrumMode mode;
    mode.eigenvalue = lambda(k);
    mode.decay = -lambda(k).real();
    const double magnitude = std::abs(lambda(k));
    mode.damping = magnitude > 0.0 ? mode.decay / magnitude : 0.0;
    ProductWithComplex(plant_.displacement, displacement_cols_, vectors_.col(k).data(),
                       &displacement_);
    const double winch = actuator_.kind == ActuatorKind::kRate
                             ? plant_.length_unit * vectors_.col(k).segment(rows_.length_state,
                                                                             plant_.num_cables()).norm()
                             : 0.0;
    mode.participation = ModeParticipation(model_, displacement_, winch);
    mode.column = k;
    modes_.push_back(mode);
  }
  decomposed_ = true;
  return true;
}

void Spectrum::Sensitivities(const std::vector<int>& which,
                             std::vector<EigenvalueSensitivity>* out) {
  const int N = plant_.num_cables();
  const int np = plant_.num_states();
  out->resize(which.size());
  if (which.empty()) return;
  // Rows u_k of V⁻¹ for the requested columns k: solve Vᵀ y = e_k.
  Eigen::MatrixXcd unit = Eigen::MatrixXcd::Zero(vectors_.rows(), which.size());
  for (size_t i = 0; i < which.size(); ++i) unit(modes_[which[i]].column, i) = 1.0;
  const Eigen::MatrixXcd left = SolveTransposed(vectors_, unit);  // column i = u_kᵀ

  Eigen::MatrixXcd i_gd, i_dg;  // (I + G D)⁻¹ (N × N), (I + D G)⁻¹ (m × m) (length)
  if (actuator_.kind == ActuatorKind::kLength) {
    const int m = static_cast<int>(plant_.D.rows());  // measurements (N for EE tensions alone)
    i_gd = (Eigen::MatrixXd::Identity(N, N) + K_T_ * plant_.D).inverse().cast<std::complex<double>>();
    i_dg = (Eigen::MatrixXd::Identity(m, m) + plant_.D * K_T_).inverse().cast<std::complex<double>>();
  }
  for (size_t i = 0; i < which.size(); ++i) {
    const Eigen::VectorXcd v = vectors_.col(modes_[which[i]].column);
    const Eigen::VectorXcd u = left.col(i);
    EigenvalueSensitivity& s = (*out)[i];
    if (actuator_.kind == ActuatorKind::kLength) {
      // A = A_p − B H C, H = (I + G D)⁻¹ G: dH = (I + G D)⁻¹ dG (I + D G)⁻¹.
      const Eigen::VectorXcd alpha = i_gd.transpose() * (plant_.B.transpose() * u);
      const Eigen::VectorXcd beta = i_dg * (plant_.C * v);
      s.dK_T = -alpha * beta.transpose();
      s.dK_L = Eigen::VectorXcd::Zero(N);
    } else {
      // Only the command rows depend on K: row i = −c (K_T [C, D] + [0, K_L])_i.
      const Eigen::VectorXcd v_l = v.segment(rows_.length_state, N);
      const Eigen::VectorXcd tension = plant_.C * v.head(np) + plant_.D * v_l;  // ΔT of the mode
      const Eigen::VectorXcd u_cmd = -rows_.factor * u.segment(rows_.first_row, N);
      s.dK_T = u_cmd * tension.transpose();
      s.dK_L = u_cmd.cwiseProduct(v_l);
    }
  }
}

}  // namespace cdpm::detail
