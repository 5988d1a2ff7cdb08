#pragma once
// Eigen::HessenbergDecomposition<Eigen::MatrixXd> (Eigen 3.4) with each Householder similarity
// applied by fused loops: H and Q are Eigen's matrixH() and matrixQ() bit for bit
// (tests/synthesis/hessenberg_reduction_test.cc). Every entry undergoes Eigen's floating-point
// operations in Eigen's order: the reflector's dot products as Eigen's SSE2 gemv kernels sum
// them (two lanes, then the odd term, for a dot down a column; column blocks of 16 or 4 beyond
// 127 columns for a dot along a row), the rank-one updates x − (τ t) e. What is saved is Eigen's
// expression set-up per product, most of the cost at the optimiser's reduced sizes (≈ 30 states).
#include <Eigen/Core>

namespace cdpm::detail {

class HessenbergReduction final {
 public:
  // Replaces *a (square) by its Hessenberg form H, zero below the subdiagonal; if q is not null,
  // *q = the orthogonal Q with A = Q H Qᵀ.
  void Compute(Eigen::MatrixXd* a, Eigen::MatrixXd* q);

 private:
  Eigen::VectorXd coeffs_;  // τ of each reflector
  Eigen::VectorXd work_;    // one dot product per row or column
  Eigen::VectorXd scaled_;  // τ e of the current reflector
};

}  // namespace cdpm::detail
