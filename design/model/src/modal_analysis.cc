#include "cdpm/design/modal_analysis.h"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "cdpm/design/ee_participation.h"
#include "cdpm/runtime/demand.h"

namespace cdpm {

Modes ComputeModes(const LinearModel& model) {
  const Eigen::MatrixXd& K = model.stiffness;
  const Eigen::MatrixXd& M = model.mass;
  CDPM_DEMAND(K.rows() == K.cols() && M.rows() == K.rows() && M.cols() == K.cols());
  const Eigen::VectorXd m = M.diagonal();
  const bool diagonal = (M - Eigen::MatrixXd(m.asDiagonal())).cwiseAbs().maxCoeff() == 0.0;

  Modes modes;
  Eigen::VectorXd lambda;
  if (diagonal) {
    CDPM_DEMAND(m.minCoeff() > 0);
    // K φ = ω² M φ  <=>  (M^{-1/2} K M^{-1/2}) v = ω² v, φ = M^{-1/2} v (mass-normalised).
    const Eigen::VectorXd s = m.cwiseSqrt().cwiseInverse();
    // The solver reads the lower triangle only.
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(s.asDiagonal() * K * s.asDiagonal());
    CDPM_DEMAND(solver.info() == Eigen::Success);
    lambda = solver.eigenvalues();
    modes.shapes = solver.eigenvectors();
    modes.shapes.array().colwise() *= s.array();
  } else {
    const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> solver(K, M, Eigen::ComputeEigenvectors | Eigen::Ax_lBx);
    CDPM_DEMAND(solver.info() == Eigen::Success);
    lambda = solver.eigenvalues();
    modes.shapes = solver.eigenvectors();
  }
  const int size = static_cast<int>(lambda.size());
  modes.frequencies_hz.resize(size);
  modes.ee_participation.resize(size);
  for (int j = 0; j < size; ++j) {
    const double w = std::sqrt(std::abs(lambda[j])) / (2 * M_PI);
    modes.frequencies_hz[j] = lambda[j] < 0 ? -w : w;
    modes.ee_participation[j] = EeParticipation(model, modes.shapes.col(j));
  }
  if (model.ee_num_dofs == 6) {
    modes.ee_participation_rotational.resize(size);
    for (int j = 0; j < size; ++j) {
      modes.ee_participation_rotational[j] = EeRotationalParticipation(model, modes.shapes.col(j));
    }
  }
  return modes;
}

}  // namespace cdpm
