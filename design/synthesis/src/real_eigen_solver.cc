// A port of Eigen 3.4's RealSchur and EigenSolver (Eigen/src/Eigenvalues/RealSchur.h and
// EigenSolver.h, Mozilla Public License 2.0, http://mozilla.org/MPL/2.0/; copyright Gael
// Guennebaud, Jitse Niesen) for real dynamic matrices. The control flow, the shifts and every
// formula are Eigen's; what differs is how the QR sweep's reflectors are applied (fused loops
// below, the same per-entry operations), so the results are Eigen's bit for bit.
#include "real_eigen_solver.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>

#include <Eigen/Jacobi>
#ifdef __SSE2__
#include <emmintrin.h>
#endif
#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif

namespace cdpm::detail {
namespace {

using Eigen::Index;

// The reflector I − τ [1; e] [1; e]ᵀ (e: 2 entries, or 1 if e1 is null) applied from the left to
// rows r..r+2 (r..r+1) of columns [c0, c1) of the column-major m; per entry exactly Eigen's
// applyHouseholderOnTheLeft: t = (e0 x1 + e1 x2) + x0, x0 −= τ t, xi −= (τ ei) t.
void ReflectRows3(Eigen::MatrixXd* m, Index r, Index c0, Index c1, double e0, double e1,
                  double tau) {
  const Index ld = m->rows();
  double* p = m->data() + r + c0 * ld;
  const double te0 = tau * e0, te1 = tau * e1;
  for (Index j = c0; j < c1; ++j, p += ld) {
    const double t = (e0 * p[1] + e1 * p[2]) + p[0];
    p[0] -= tau * t;
    p[1] -= te0 * t;
    p[2] -= te1 * t;
  }
}
void ReflectRows2(Eigen::MatrixXd* m, Index r, Index c0, Index c1, double e0, double tau) {
  const Index ld = m->rows();
  double* p = m->data() + r + c0 * ld;
  const double te0 = tau * e0;
  for (Index j = c0; j < c1; ++j, p += ld) {
    const double t = e0 * p[1] + p[0];
    p[0] -= tau * t;
    p[1] -= te0 * t;
  }
}
#if defined(__x86_64__) && defined(__GNUC__)
// Four rows at a time where the CPU has AVX2 (chosen at run time: the build stays baseline
// x86-64). No FMA is enabled here, so each lane does the same IEEE operations as the scalar loop.
// Returns the first row left to do.
__attribute__((target("avx2"))) Index ReflectColumns3Avx2(double* a, double* b, double* d, Index i,
                                                          Index r1, double e0, double e1,
                                                          double tau) {
  const __m256d ve0 = _mm256_set1_pd(e0), ve1 = _mm256_set1_pd(e1), vtau = _mm256_set1_pd(tau);
  for (; i + 3 < r1; i += 4) {
    const __m256d va = _mm256_loadu_pd(a + i), vb = _mm256_loadu_pd(b + i), vd = _mm256_loadu_pd(d + i);
    const __m256d tt = _mm256_mul_pd(
        vtau, _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(vb, ve0), _mm256_mul_pd(vd, ve1)), va));
    _mm256_storeu_pd(a + i, _mm256_sub_pd(va, tt));
    _mm256_storeu_pd(b + i, _mm256_sub_pd(vb, _mm256_mul_pd(tt, ve0)));
    _mm256_storeu_pd(d + i, _mm256_sub_pd(vd, _mm256_mul_pd(tt, ve1)));
  }
  return i;
}
// Read once at start-up; __builtin_cpu_init first, since this initialiser may run before
// libgcc's own constructor that fills the CPU model.
bool CpuHasAvx2() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2");
}
const bool kHasAvx2 = CpuHasAvx2();
#endif

// From the right to columns c..c+2 (c..c+1) of rows [r0, r1); per entry Eigen's
// applyHouseholderOnTheRight: t = (x1 e0 + x2 e1) + x0, x0 −= τ t, xi −= (τ t) ei.
// Several rows at a time with AVX2 or SSE2 where there are: the same IEEE operations in each lane.
void ReflectColumns3(Eigen::MatrixXd* m, Index r0, Index r1, Index c, double e0, double e1,
                     double tau) {
  double* a = m->data() + c * m->rows();
  double* b = a + m->rows();
  double* d = b + m->rows();
  Index i = r0;
#if defined(__x86_64__) && defined(__GNUC__)
  if (kHasAvx2) i = ReflectColumns3Avx2(a, b, d, i, r1, e0, e1, tau);
#endif
#ifdef __SSE2__
  const __m128d ve0 = _mm_set1_pd(e0), ve1 = _mm_set1_pd(e1), vtau = _mm_set1_pd(tau);
  for (; i + 1 < r1; i += 2) {
    const __m128d va = _mm_loadu_pd(a + i), vb = _mm_loadu_pd(b + i), vd = _mm_loadu_pd(d + i);
    const __m128d tt =
        _mm_mul_pd(vtau, _mm_add_pd(_mm_add_pd(_mm_mul_pd(vb, ve0), _mm_mul_pd(vd, ve1)), va));
    _mm_storeu_pd(a + i, _mm_sub_pd(va, tt));
    _mm_storeu_pd(b + i, _mm_sub_pd(vb, _mm_mul_pd(tt, ve0)));
    _mm_storeu_pd(d + i, _mm_sub_pd(vd, _mm_mul_pd(tt, ve1)));
  }
#endif
  for (; i < r1; ++i) {
    const double t = (b[i] * e0 + d[i] * e1) + a[i];
    const double tt = tau * t;
    a[i] -= tt;
    b[i] -= tt * e0;
    d[i] -= tt * e1;
  }
}
void ReflectColumns2(Eigen::MatrixXd* m, Index r0, Index r1, Index c, double e0, double tau) {
  double* a = m->data() + c * m->rows();
  double* b = a + m->rows();
  Index i = r0;
#ifdef __SSE2__
  const __m128d ve0 = _mm_set1_pd(e0), vtau = _mm_set1_pd(tau);
  for (; i + 1 < r1; i += 2) {
    const __m128d va = _mm_loadu_pd(a + i), vb = _mm_loadu_pd(b + i);
    const __m128d tt = _mm_mul_pd(vtau, _mm_add_pd(_mm_mul_pd(vb, ve0), va));
    _mm_storeu_pd(a + i, _mm_sub_pd(va, tt));
    _mm_storeu_pd(b + i, _mm_sub_pd(vb, _mm_mul_pd(tt, ve0)));
  }
#endif
  for (; i < r1; ++i) {
    const double t = b[i] * e0 + a[i];
    const double tt = tau * t;
    a[i] -= tt;
    b[i] -= tt * e0;
  }
}

}  // namespace

bool RealEigenSolver::Schur(const Eigen::MatrixXd& a, bool compute_u) {
  const Index size = a.rows();
  const double scale = a.cwiseAbs().maxCoeff();
  if (scale < std::numeric_limits<double>::min()) {
    t_.setZero(size, size);
    if (compute_u) u_.setIdentity(size, size);
    return true;
  }
  t_ = a / scale;
  hessenberg_.Compute(&t_, compute_u ? &u_ : nullptr);  // Eigen's H and Q, bit for bit

  const Index max_iterations = 40 * size;  // Eigen's m_maxIterationsPerRow × rows
  Index iu = size - 1;
  Index iter = 0, total_iter = 0;
  double exshift = 0.0;
  double norm = 0.0;  // computeNormOfT
  for (Index j = 0; j < size; ++j) norm += t_.col(j).segment(0, std::min(size, j + 2)).cwiseAbs().sum();
  const double eps = std::numeric_limits<double>::epsilon();
  const double zero = std::max(norm * eps * eps, std::numeric_limits<double>::min());
  if (norm != 0.0) {
    while (iu >= 0) {
      Index il = iu;  // findSmallSubdiagEntry
      while (il > 0) {
        double s = std::abs(t_(il - 1, il - 1)) + std::abs(t_(il, il));
        s = std::max(s * eps, zero);
        if (std::abs(t_(il, il - 1)) <= s) break;
        --il;
      }
      if (il == iu) {  // one root found
        t_(iu, iu) = t_(iu, iu) + exshift;
        if (iu > 0) t_(iu, iu - 1) = 0.0;
        --iu;
        iter = 0;
      } else if (il == iu - 1) {  // two roots found
        SplitOffTwoRows(iu, compute_u, exshift);
        iu -= 2;
        iter = 0;
      } else {
        Eigen::Vector3d first = Eigen::Vector3d::Zero(), shift;
        ComputeShift(iu, iter, exshift, shift);
        ++iter;
        ++total_iter;
        if (total_iter > max_iterations) break;
        Index im = 0;
        InitFrancisStep(il, iu, shift, im, first);
        FrancisStep(il, im, iu, compute_u, first);
      }
    }
  }
  t_ *= scale;
  return total_iter <= max_iterations;
}

void RealEigenSolver::SplitOffTwoRows(Index iu, bool compute_u, double exshift) {
  const Index size = t_.cols();
  const double p = 0.5 * (t_(iu - 1, iu - 1) - t_(iu, iu));
  const double q = p * p + t_(iu, iu - 1) * t_(iu - 1, iu);
  t_(iu, iu) += exshift;
  t_(iu - 1, iu - 1) += exshift;
  if (q >= 0.0) {  // two real eigenvalues
    const double z = std::sqrt(std::abs(q));
    Eigen::JacobiRotation<double> rot;
    if (p >= 0.0) {
      rot.makeGivens(p + z, t_(iu, iu - 1));
    } else {
      rot.makeGivens(p - z, t_(iu, iu - 1));
    }
    t_.rightCols(size - iu + 1).applyOnTheLeft(iu - 1, iu, rot.adjoint());
    t_.topRows(iu + 1).applyOnTheRight(iu - 1, iu, rot);
    t_(iu, iu - 1) = 0.0;
    if (compute_u) u_.applyOnTheRight(iu - 1, iu, rot);
  }
  if (iu > 1) t_(iu - 1, iu - 2) = 0.0;
}

void RealEigenSolver::ComputeShift(Index iu, Index iter, double& exshift, Eigen::Vector3d& shift) {
  shift(0) = t_(iu, iu);
  shift(1) = t_(iu - 1, iu - 1);
  shift(2) = t_(iu, iu - 1) * t_(iu - 1, iu);
  if (iter == 10) {  // Wilkinson's original ad hoc shift
    exshift += shift(0);
    for (Index i = 0; i <= iu; ++i) t_(i, i) -= shift(0);
    const double s = std::abs(t_(iu, iu - 1)) + std::abs(t_(iu - 1, iu - 2));
    shift(0) = 0.75 * s;
    shift(1) = 0.75 * s;
    shift(2) = -0.4375 * s * s;
  }
  if (iter == 30) {  // MATLAB's new ad hoc shift
    double s = (shift(1) - shift(0)) / 2.0;
    s = s * s + shift(2);
    if (s > 0.0) {
      s = std::sqrt(s);
      if (shift(1) < shift(0)) s = -s;
      s = s + (shift(1) - shift(0)) / 2.0;
      s = shift(0) - shift(2) / s;
      exshift += s;
      for (Index i = 0; i <= iu; ++i) t_(i, i) -= s;
      shift.setConstant(0.964);
    }
  }
}

void RealEigenSolver::InitFrancisStep(Index il, Index iu, const Eigen::Vector3d& shift, Index& im,
                                      Eigen::Vector3d& v) const {
  for (im = iu - 2; im >= il; --im) {
    const double tmm = t_(im, im);
    const double r = shift(0) - tmm;
    const double s = shift(1) - tmm;
    v(0) = (r * s - shift(2)) / t_(im + 1, im) + t_(im, im + 1);
    v(1) = t_(im + 1, im + 1) - tmm - r - s;
    v(2) = t_(im + 2, im + 1);
    if (im == il) break;
    const double lhs = t_(im, im - 1) * (std::abs(v(1)) + std::abs(v(2)));
    const double rhs = v(0) * (std::abs(t_(im - 1, im - 1)) + std::abs(tmm) + std::abs(t_(im + 1, im + 1)));
    if (std::abs(lhs) < std::numeric_limits<double>::epsilon() * rhs) break;
  }
}

void RealEigenSolver::FrancisStep(Index il, Index im, Index iu, bool compute_u,
                                  const Eigen::Vector3d& first) {
  const Index size = t_.cols();
  for (Index k = im; k <= iu - 2; ++k) {
    const bool first_iteration = k == im;
    const Eigen::Vector3d v = first_iteration ? first : Eigen::Vector3d(t_.block<3, 1>(k, k - 1));
    double tau = 0.0, beta = 0.0;
    Eigen::Vector2d ess;
    v.makeHouseholder(ess, tau, beta);
    if (beta != 0.0) {
      if (first_iteration && k > il) {
        t_(k, k - 1) = -t_(k, k - 1);
      } else if (!first_iteration) {
        t_(k, k - 1) = beta;
      }
      if (tau != 0.0) {  // Eigen's reflector is the identity then
        ReflectRows3(&t_, k, k, size, ess(0), ess(1), tau);
        ReflectColumns3(&t_, 0, std::min(iu, k + 3) + 1, k, ess(0), ess(1), tau);
        if (compute_u) ReflectColumns3(&u_, 0, size, k, ess(0), ess(1), tau);
      }
    }
  }
  const Eigen::Vector2d v = t_.block<2, 1>(iu - 1, iu - 2);
  double tau = 0.0, beta = 0.0;
  Eigen::Matrix<double, 1, 1> ess;
  v.makeHouseholder(ess, tau, beta);
  if (beta != 0.0) {
    t_(iu - 1, iu - 2) = beta;
    if (tau != 0.0) {
      ReflectRows2(&t_, iu - 1, iu - 1, size, ess(0), tau);
      ReflectColumns2(&t_, 0, iu + 1, iu - 1, ess(0), tau);
      if (compute_u) ReflectColumns2(&u_, 0, size, iu - 1, ess(0), tau);
    }
  }
  for (Index i = im + 2; i <= iu; ++i) {  // the round-off below the subdiagonal
    t_(i, i - 2) = 0.0;
    if (i > im + 2) t_(i, i - 3) = 0.0;
  }
}

bool RealEigenSolver::Compute(const Eigen::MatrixXd& a, bool compute_vectors) {
  if (!Schur(a, compute_vectors)) return false;
  const Index size = a.cols();
  values_.resize(size);
  for (Index i = 0; i < size;) {
    if (i == size - 1 || t_(i + 1, i) == 0.0) {
      values_(i) = t_(i, i);
      if (!std::isfinite(t_(i, i))) return false;
      ++i;
    } else {
      const double p = 0.5 * (t_(i, i) - t_(i + 1, i + 1));
      double z = 0.0;
      {  // z = sqrt(|p² + t(i+1,i) t(i,i+1)|) without overflow
        double t0 = t_(i + 1, i);
        double t1 = t_(i, i + 1);
        const double maxval = std::max(std::abs(p), std::max(std::abs(t0), std::abs(t1)));
        t0 /= maxval;
        t1 /= maxval;
        const double p0 = p / maxval;
        z = maxval * std::sqrt(std::abs(p0 * p0 + t0 * t1));
      }
      values_(i) = std::complex<double>(t_(i + 1, i + 1) + p, z);
      values_(i + 1) = std::complex<double>(t_(i + 1, i + 1) + p, -z);
      if (!(std::isfinite(values_(i).real()) && std::isfinite(values_(i).imag()))) return false;
      i += 2;
    }
  }
  if (compute_vectors) BackSubstitute();
  return true;
}

// EigenSolver::doComputeEigenvectors.
void RealEigenSolver::BackSubstitute() {
  using Complex = std::complex<double>;
  const Index size = u_.cols();
  const double eps = std::numeric_limits<double>::epsilon();
  double norm = 0.0;
  for (Index j = 0; j < size; ++j) {
    norm += t_.row(j).segment(std::max(j - 1, Index(0)), size - std::max(j - 1, Index(0))).cwiseAbs().sum();
  }
  if (norm == 0.0) return;
  for (Index n = size - 1; n >= 0; n--) {
    const double p = values_(n).real();
    const double q = values_(n).imag();
    if (q == 0.0) {  // real vector
      double lastr = 0.0, lastw = 0.0;
      Index l = n;
      t_(n, n) = 1.0;
      for (Index i = n - 1; i >= 0; i--) {
        const double w = t_(i, i) - p;
        const double r = t_.row(i).segment(l, n - l + 1).dot(t_.col(n).segment(l, n - l + 1));
        if (values_(i).imag() < 0.0) {
          lastw = w;
          lastr = r;
        } else {
          l = i;
          if (values_(i).imag() == 0.0) {
            t_(i, n) = w != 0.0 ? -r / w : -r / (eps * norm);
          } else {  // solve real equations
            const double x = t_(i, i + 1);
            const double y = t_(i + 1, i);
            const double denom = (values_(i).real() - p) * (values_(i).real() - p) +
                                 values_(i).imag() * values_(i).imag();
            const double t = (x * lastr - lastw * r) / denom;
            t_(i, n) = t;
            t_(i + 1, n) = std::abs(x) > std::abs(lastw) ? (-r - w * t) / x : (-lastr - y * t) / lastw;
          }
          const double t = std::abs(t_(i, n));  // overflow control
          if ((eps * t) * t > 1.0) t_.col(n).tail(size - i) /= t;
        }
      }
    } else if (q < 0.0 && n > 0) {  // complex vector
      double lastra = 0.0, lastsa = 0.0, lastw = 0.0;
      Index l = n - 1;
      if (std::abs(t_(n, n - 1)) > std::abs(t_(n - 1, n))) {
        t_(n - 1, n - 1) = q / t_(n, n - 1);
        t_(n - 1, n) = -(t_(n, n) - p) / t_(n, n - 1);
      } else {
        const Complex cc = Complex(0.0, -t_(n - 1, n)) / Complex(t_(n - 1, n - 1) - p, q);
        t_(n - 1, n - 1) = cc.real();
        t_(n - 1, n) = cc.imag();
      }
      t_(n, n - 1) = 0.0;
      t_(n, n) = 1.0;
      for (Index i = n - 2; i >= 0; i--) {
        const double ra = t_.row(i).segment(l, n - l + 1).dot(t_.col(n - 1).segment(l, n - l + 1));
        const double sa = t_.row(i).segment(l, n - l + 1).dot(t_.col(n).segment(l, n - l + 1));
        const double w = t_(i, i) - p;
        if (values_(i).imag() < 0.0) {
          lastw = w;
          lastra = ra;
          lastsa = sa;
        } else {
          l = i;
          if (values_(i).imag() == 0.0) {
            const Complex cc = Complex(-ra, -sa) / Complex(w, q);
            t_(i, n - 1) = cc.real();
            t_(i, n) = cc.imag();
          } else {  // solve complex equations
            const double x = t_(i, i + 1);
            const double y = t_(i + 1, i);
            double vr = (values_(i).real() - p) * (values_(i).real() - p) +
                        values_(i).imag() * values_(i).imag() - q * q;
            const double vi = (values_(i).real() - p) * 2.0 * q;
            if (vr == 0.0 && vi == 0.0) {
              vr = eps * norm * (std::abs(w) + std::abs(q) + std::abs(x) + std::abs(y) + std::abs(lastw));
            }
            Complex cc = Complex(x * lastra - lastw * ra + q * sa, x * lastsa - lastw * sa - q * ra) /
                         Complex(vr, vi);
            t_(i, n - 1) = cc.real();
            t_(i, n) = cc.imag();
            if (std::abs(x) > (std::abs(lastw) + std::abs(q))) {
              t_(i + 1, n - 1) = (-ra - w * t_(i, n - 1) + q * t_(i, n)) / x;
              t_(i + 1, n) = (-sa - w * t_(i, n) - q * t_(i, n - 1)) / x;
            } else {
              cc = Complex(-lastra - y * t_(i, n - 1), -lastsa - y * t_(i, n)) / Complex(lastw, q);
              t_(i + 1, n - 1) = cc.real();
              t_(i + 1, n) = cc.imag();
            }
          }
          const double t = std::max(std::abs(t_(i, n - 1)), std::abs(t_(i, n)));  // overflow control
          if ((eps * t) * t > 1.0) t_.block(i, n - 1, size - i, 2) /= t;
        }
      }
      n--;  // the pair is done
    }
  }
  work_.resize(size);  // one column of the product, kept between calls
  for (Index j = size - 1; j >= 0; j--) {  // back to the original basis
    work_.noalias() = u_.leftCols(j + 1) * t_.col(j).segment(0, j + 1);
    u_.col(j) = work_;
  }
}

Eigen::MatrixXcd RealEigenSolver::eigenvectors() const {
  const double precision = 2.0 * std::numeric_limits<double>::epsilon();
  const Index n = u_.cols();
  Eigen::MatrixXcd v(n, n);
  for (Index j = 0; j < n; ++j) {
    if (Eigen::internal::isMuchSmallerThan(values_(j).imag(), values_(j).real(), precision) || j + 1 == n) {
      v.col(j) = u_.col(j).cast<std::complex<double>>();
      v.col(j).normalize();
    } else {
      for (Index i = 0; i < n; ++i) {
        v(i, j) = std::complex<double>(u_(i, j), u_(i, j + 1));
        v(i, j + 1) = std::complex<double>(u_(i, j), -u_(i, j + 1));
      }
      v.col(j).normalize();
      v.col(j + 1).normalize();
      ++j;
    }
  }
  return v;
}

}  // namespace cdpm::detail
