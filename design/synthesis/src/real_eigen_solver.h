#pragma once
// Eigen::EigenSolver<Eigen::MatrixXd> (Eigen 3.4: Hessenberg reduction, Francis double-shift QR,
// back-substitution), with the Householder reflectors of the QR sweeps applied by fused loops
// over the rows and columns they touch. Every entry of T and U undergoes the same floating-point
// operations in the same order as in Eigen, so the eigenvalues and eigenvectors are Eigen's bit
// for bit (tests/synthesis/real_eigen_solver_test.cc), in ≈ 0.6 of the time: the sweeps are
// most of a closed-loop decomposition, and Eigen applies each 3-row reflector through
// expression temporaries (docs/synthesis.md, "Cost of a decomposition").
#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include "hessenberg_reduction.h"

namespace cdpm::detail {

class RealEigenSolver final {
 public:
  // Decomposes a (square, real). Returns false where EigenSolver's info() is not Success (no
  // convergence, or a non-finite eigenvalue); the accessors are then meaningless.
  bool Compute(const Eigen::MatrixXd& a, bool compute_vectors);
  // As EigenSolver::eigenvalues(): conjugate pairs adjacent, positive imaginary part first.
  const Eigen::VectorXcd& eigenvalues() const { return values_; }
  // As EigenSolver::eigenvectors(): column j belongs to eigenvalues()(j), unit 2-norm.
  // Only after Compute(..., true).
  Eigen::MatrixXcd eigenvectors() const;

 private:
  bool Schur(const Eigen::MatrixXd& a, bool compute_u);
  void FrancisStep(Eigen::Index il, Eigen::Index im, Eigen::Index iu, bool compute_u,
                   const Eigen::Vector3d& first);
  void SplitOffTwoRows(Eigen::Index iu, bool compute_u, double exshift);
  void ComputeShift(Eigen::Index iu, Eigen::Index iter, double& exshift, Eigen::Vector3d& shift);
  void InitFrancisStep(Eigen::Index il, Eigen::Index iu, const Eigen::Vector3d& shift,
                       Eigen::Index& im, Eigen::Vector3d& first) const;
  void BackSubstitute();

  HessenbergReduction hessenberg_;
  Eigen::MatrixXd t_;  // the real Schur form (then the eigenvectors of T, back-substituted)
  Eigen::MatrixXd u_;  // the Schur vectors (then the eigenvectors, unnormalised)
  Eigen::VectorXd work_;
  Eigen::VectorXcd values_;
};

}  // namespace cdpm::detail
