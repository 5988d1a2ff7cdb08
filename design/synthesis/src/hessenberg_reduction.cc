// A port of Eigen 3.4's HessenbergDecomposition::_compute, matrixQ().evalTo and matrixH()
// (Eigen/src/Eigenvalues/HessenbergDecomposition.h, Householder/Householder.h and
// HouseholderSequence.h, Core/products/GeneralMatrixVector.h; Mozilla Public License 2.0,
// http://mozilla.org/MPL/2.0/; copyright Gael Guennebaud, Jitse Niesen). The reflectors are
// Eigen's own (makeHouseholderInPlace); applyHouseholderOnTheLeft / OnTheRight are fused loops
// doing Eigen's per-entry operations in Eigen's order, so H and Q are Eigen's bit for bit.
#include "hessenberg_reduction.h"

#include <algorithm>

#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include <Eigen/Householder>

#include "avx2_clone.h"

namespace cdpm::detail {
namespace {

using Eigen::Index;

// Eigen's applyHouseholderOnTheLeft of I − τ [1; e] [1; e]ᵀ on rows [r0, r0 + rows) and columns
// [c0, c1) of the column-major m (e: rows − 1 entries; te: room for as many). Per column:
// t = Σ e_j x_j as Eigen's row-major gemv sums it (even and odd terms in two lanes, the lanes
// added, then the odd count's last term), t += x_0, x_0 −= τ t, x_j −= t (τ e_j).
CDPM_AVX2_CLONE void ReflectLeft(Eigen::MatrixXd* m, Index r0, Index rows, Index c0, Index c1, const double* e,
                 double tau, double* te) {
  const Index ld = m->rows();
  if (rows == 1) {
    const double factor = 1.0 - tau;
    for (Index c = c0; c < c1; ++c) m->data()[r0 + c * ld] *= factor;
    return;
  }
  if (tau == 0.0) return;
  const Index ne = rows - 1;
  for (Index j = 0; j < ne; ++j) te[j] = tau * e[j];
  for (Index c = c0; c < c1; ++c) {
    double* x0 = m->data() + r0 + c * ld;
    double* x = x0 + 1;
    Index j = 0;
#ifdef __SSE2__
    __m128d lanes = _mm_setzero_pd();
    for (; j + 2 <= ne; j += 2) {
      lanes = _mm_add_pd(_mm_mul_pd(_mm_loadu_pd(x + j), _mm_loadu_pd(e + j)), lanes);
    }
    double dot = _mm_cvtsd_f64(_mm_add_sd(lanes, _mm_unpackhi_pd(lanes, lanes)));
#else
    double lane0 = 0.0, lane1 = 0.0;
    for (; j + 2 <= ne; j += 2) {
      lane0 = x[j] * e[j] + lane0;
      lane1 = x[j + 1] * e[j + 1] + lane1;
    }
    double dot = lane0 + lane1;
#endif
    for (; j < ne; ++j) dot += x[j] * e[j];
    const double t = (0.0 + dot) + *x0;  // the product into a zeroed tmp, then tmp += row(0)
    *x0 -= tau * t;
    for (j = 0; j < ne; ++j) x[j] -= t * te[j];
  }
}

// Eigen's applyHouseholderOnTheRight of I − τ [1; e] [1; e]ᵀ on rows [0, rows) and columns
// [c0, c0 + cols) (e: cols − 1 entries). Per row: t = Σ x_j e_j summed in order as Eigen's
// column-major gemv does (in blocks of 16 or 4 columns from 128 columns on, each block's sum
// added to the total), t += x_0, x_0 −= τ t, x_j −= e_j (τ t). work: room for 2 rows entries.
CDPM_AVX2_CLONE void ReflectRight(Eigen::MatrixXd* m, Index rows, Index c0, Index cols, const double* e,
                  double tau, double* work) {
  const Index ld = m->rows();
  double* x0 = m->data() + c0 * ld;
  if (cols == 1) {
    const double factor = 1.0 - tau;
    for (Index r = 0; r < rows; ++r) x0[r] *= factor;
    return;
  }
  if (tau == 0.0) return;
  const Index ne = cols - 1;
  const Index block = ne < 128 ? ne : (ld * Index(sizeof(double)) < 32000 ? 16 : 4);
  double* total = work;
  double* partial = work + rows;
  std::fill(total, total + rows, 0.0);
  for (Index j2 = 0; j2 < ne; j2 += block) {
    const Index jend = std::min(j2 + block, ne);
    std::fill(partial, partial + rows, 0.0);
    for (Index j = j2; j < jend; ++j) {
      const double* x = x0 + (j + 1) * ld;
      const double ej = e[j];
      for (Index r = 0; r < rows; ++r) partial[r] = x[r] * ej + partial[r];
    }
    for (Index r = 0; r < rows; ++r) total[r] = partial[r] + total[r];
  }
  for (Index r = 0; r < rows; ++r) {
    const double t = total[r] + x0[r];  // tmp += col(0)
    x0[r] -= tau * t;
    total[r] = tau * t;
  }
  for (Index j = 0; j < ne; ++j) {
    double* x = x0 + (j + 1) * ld;
    const double ej = e[j];
    for (Index r = 0; r < rows; ++r) x[r] -= ej * total[r];
  }
}

}  // namespace

void HessenbergReduction::Compute(Eigen::MatrixXd* a, Eigen::MatrixXd* q) {
  const Index n = a->rows();
  if (n < 2) {  // Eigen leaves such a matrix as it is; Q = I
    if (q != nullptr) q->setIdentity(n, n);
    return;
  }
  coeffs_.resize(n - 1);
  work_.resize(2 * n);
  scaled_.resize(n);
  for (Index i = 0; i < n - 1; ++i) {  // HessenbergDecomposition::_compute
    const Index remaining = n - i - 1;
    double beta = 0.0, h = 0.0;
    a->col(i).tail(remaining).makeHouseholderInPlace(h, beta);
    (*a)(i + 1, i) = beta;
    coeffs_(i) = h;
    const double* e = a->data() + (i + 2) + i * n;  // the essential part, rows i+2..n-1
    ReflectLeft(a, i + 1, remaining, i + 1, n, e, h, scaled_.data());
    ReflectRight(a, n, i + 1, remaining, e, h, work_.data());
  }
  if (q != nullptr) {
    // matrixQ().evalTo: Eigen applies more than 48 reflectors by blocks (GEMM), fewer one by one.
    const Index length = n - 1;
    if (length > 48) {
      Eigen::HouseholderSequence<Eigen::MatrixXd, Eigen::VectorXd> sequence(*a, coeffs_);
      sequence.setLength(length).setShift(1);
      sequence.evalTo(*q, work_);
    } else {
      q->setIdentity(n, n);
      for (Index k = length - 1; k >= 0; --k) {
        const Index corner = n - k - 1;
        ReflectLeft(q, k + 1, corner, k + 1, n, a->data() + (k + 2) + k * n, coeffs_(k),
                    scaled_.data());
      }
    }
  }
  // matrixH(): the reflectors' storage below the subdiagonal cleared.
  for (Index j = 0; j + 2 < n; ++j) a->col(j).tail(n - j - 2).setZero();
}

}  // namespace cdpm::detail
