#include "first_order_plant.h"

#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "cdpm/design/ee_participation.h"
#include "cdpm/runtime/demand.h"

namespace cdpm::detail {

FirstOrderPlant PhysicalPlant(const LinearModel& model) {
  const int n = model.num_dofs();
  const int N = model.num_cables();
  const Eigen::LLT<Eigen::MatrixXd> mass(model.mass);
  CDPM_DEMAND(mass.info() == Eigen::Success);
  FirstOrderPlant plant;
  plant.A = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  plant.A.topRightCorner(n, n).setIdentity();
  plant.A.bottomLeftCorner(n, n) = -mass.solve(model.stiffness);
  plant.A.bottomRightCorner(n, n) = -mass.solve(model.damping);
  plant.B = Eigen::MatrixXd::Zero(2 * n, N);
  plant.B.bottomRows(n) = mass.solve(model.input);
  plant.C = Eigen::MatrixXd::Zero(N, 2 * n);
  plant.C.leftCols(n) = model.output;
  plant.D = model.feedthrough.asDiagonal();
  plant.displacement = Eigen::MatrixXd::Zero(n, 2 * n);
  plant.displacement.leftCols(n).setIdentity();
  return plant;
}

FirstOrderPlant ModalPlant(const LinearModel& model, const ModalSelection& selection,
                           double length_unit) {
  const int n = model.num_dofs();
  const int N = model.num_cables();
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> modes(model.stiffness,
                                                                        model.mass);
  CDPM_DEMAND(modes.info() == Eigen::Success);
  const Eigen::VectorXd omega2 = modes.eigenvalues();  // ascending
  CDPM_DEMAND(omega2(0) > 0.0);                        // an equilibrium of a taut robot
  const Eigen::MatrixXd& all = modes.eigenvectors();   // mass-normalised
  const double limit = selection.cutoff_hz > 0.0 ? std::pow(2.0 * M_PI * selection.cutoff_hz, 2)
                                                 : std::numeric_limits<double>::infinity();
  const double d_ref = model.feedthrough.cwiseAbs().mean();
  std::vector<int> kept, quasi_static;
  for (int i = 0; i < n; ++i) {
    if (omega2(i) >= limit) {
      quasi_static.push_back(i);
      continue;
    }
    const double coupling =
        (model.output * all.col(i)).norm() * (model.input.transpose() * all.col(i)).norm() /
        (omega2(i) * d_ref);
    if (coupling >= selection.coupling_min ||
        EeParticipation(model, all.col(i)) >= selection.participation_keep) {
      kept.push_back(i);
    } else {
      quasi_static.push_back(i);  // its static compliance still matters to slow (real) modes
    }
  }
  if (kept.empty()) kept.push_back(0);
  const int r = static_cast<int>(kept.size());
  Eigen::MatrixXd phi(n, r);
  Eigen::VectorXd omega(r);
  for (int j = 0; j < r; ++j) {
    phi.col(j) = all.col(kept[j]);
    omega(j) = std::sqrt(omega2(kept[j]));
  }
  FirstOrderPlant plant;
  plant.length_unit = length_unit;
  plant.A = Eigen::MatrixXd::Zero(2 * r, 2 * r);
  plant.A.topRightCorner(r, r) = omega.asDiagonal();
  plant.A.bottomLeftCorner(r, r) = -Eigen::MatrixXd(omega.asDiagonal());
  plant.A.bottomRightCorner(r, r) = -phi.transpose() * model.damping * phi;
  plant.B = Eigen::MatrixXd::Zero(2 * r, N);
  plant.B.bottomRows(r) = length_unit * (phi.transpose() * model.input);
  plant.C = Eigen::MatrixXd::Zero(N, 2 * r);
  plant.C.leftCols(r) = model.output * phi * omega.cwiseInverse().asDiagonal();
  Eigen::MatrixXd d = model.feedthrough.asDiagonal();
  for (int i : quasi_static) {
    d += (model.output * all.col(i)) * (all.col(i).transpose() * model.input) / omega2(i);
  }
  plant.D = length_unit * d;
  plant.displacement = Eigen::MatrixXd::Zero(n, 2 * r);
  plant.displacement.leftCols(r) = phi * omega.cwiseInverse().asDiagonal();
  return plant;
}

CommandRows CommandRowsOf(const FirstOrderPlant& plant, const ActuatorModel& actuator) {
  const int np = plant.num_states();
  const int N = plant.num_cables();
  if (actuator.kind == ActuatorKind::kLength) return {-1, -1, 1.0};
  if (actuator.winch_lag > 0.0) return {np + N, np, 1.0 / actuator.winch_lag};
  return {np, np, 1.0};
}

bool AssembleClosedLoop(const FirstOrderPlant& plant, const ActuatorModel& actuator,
                        const Eigen::MatrixXd& K_T, const Eigen::VectorXd& K_L,
                        Eigen::MatrixXd* a_cl) {
  const int np = plant.num_states();
  const int N = plant.num_cables();
  if (actuator.kind == ActuatorKind::kLength) {
    // ΔL = −(I + K_T D)⁻¹ K_T C x_p.
    const Eigen::PartialPivLU<Eigen::MatrixXd> lu(Eigen::MatrixXd::Identity(N, N) + K_T * plant.D);
    const double rcond = lu.rcond();
    if (!(rcond > 1e-13)) return false;
    *a_cl = plant.A - plant.B * lu.solve(K_T * plant.C);
    return true;
  }
  const CommandRows rows = CommandRowsOf(plant, actuator);
  const int ns = rows.first_row + N;
  a_cl->setZero(ns, ns);
  a_cl->topLeftCorner(np, np) = plant.A;
  a_cl->block(0, np, np, N) = plant.B;
  const double c = rows.factor;
  a_cl->block(rows.first_row, 0, N, np) = -c * (K_T * plant.C);
  a_cl->block(rows.first_row, np, N, N) = -c * (K_T * plant.D);
  a_cl->block(rows.first_row, np, N, N).diagonal() -= c * K_L;
  if (rows.first_row != np) {  // lag: ℓ̇ = ν, τ ν̇ = −ν + u
    a_cl->block(np, np + N, N, N).setIdentity();
    a_cl->block(np + N, np + N, N, N).diagonal().setConstant(-c);
  }
  return true;
}

}  // namespace cdpm::detail
