#include "first_order_plant.h"

#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "cdpm/design/ee_participation.h"
#include "cdpm/runtime/demand.h"
#include "cdpm/runtime/input_error.h"

namespace cdpm::detail {

MeasuredRows MeasuredRowsOf(const LinearModel& model, const SensorSet& sensors) {
  const int n = model.num_dofs();
  const int N = model.num_cables();
  const int m = NumMeasurements(sensors, N, model.ee_num_dofs);
  MeasuredRows rows;
  if (!sensors.anchor_tension && !sensors.ee_velocity) {  // the paper's set: the model as it is
    rows.position = model.output;
    rows.velocity = Eigen::MatrixXd::Zero(N, n);
    rows.length = model.feedthrough.asDiagonal();
    return rows;
  }
  rows.position.setZero(m, n);
  rows.velocity.setZero(m, n);
  rows.length.setZero(m, N);
  rows.position.topRows(N) = model.output;
  rows.length.topRows(N).diagonal() = model.feedthrough;
  int row = N;
  if (sensors.anchor_tension) {
    if (model.anchor_output.rows() != N || model.anchor_output.cols() != n ||
        model.anchor_feedthrough.size() != N) {
      throw InputError(
          "sensors: anchor-tension needs the model's anchor-end tension rows (Linearize fills "
          "them); this linear model has none");
    }
    rows.position.middleRows(row, N) = model.anchor_output;
    rows.length.middleRows(row, N).diagonal() = model.anchor_feedthrough;
    row += N;
  }
  if (sensors.ee_velocity) {
    // A point mass's velocity, or a platform's twist [Δṗ; Δθ̇]: the centre of mass's velocity and,
    // Δθ being a small rotation in the world frame (model.md §9), the world-frame angular velocity.
    const int e = model.ee_num_dofs;
    CDPM_DEMAND(model.ee_dof >= 0 && model.ee_dof + e <= n);
    for (int a = 0; a < e; ++a) rows.velocity(row + a, model.ee_dof + a) = 1.0;
    row += e;
  }
  CDPM_DEMAND(row == m);
  return rows;
}

FirstOrderPlant PhysicalPlant(const LinearModel& model, const SensorSet& sensors) {
  const int n = model.num_dofs();
  const int N = model.num_cables();
  const MeasuredRows measured = MeasuredRowsOf(model, sensors);
  const Eigen::LLT<Eigen::MatrixXd> mass(model.mass);
  CDPM_DEMAND(mass.info() == Eigen::Success);
  FirstOrderPlant plant;
  plant.A = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  plant.A.topRightCorner(n, n).setIdentity();
  plant.A.bottomLeftCorner(n, n) = -mass.solve(model.stiffness);
  plant.A.bottomRightCorner(n, n) = -mass.solve(model.damping);
  plant.B = Eigen::MatrixXd::Zero(2 * n, N);
  plant.B.bottomRows(n) = mass.solve(model.input);
  plant.C = Eigen::MatrixXd::Zero(measured.position.rows(), 2 * n);
  plant.C.leftCols(n) = measured.position;
  plant.C.rightCols(n) = measured.velocity;
  plant.D = measured.length;
  plant.displacement = Eigen::MatrixXd::Zero(n, 2 * n);
  plant.displacement.leftCols(n).setIdentity();
  return plant;
}

FirstOrderPlant ModalPlant(const LinearModel& model, const ModalSelection& selection,
                           double length_unit, const SensorSet& sensors) {
  const int n = model.num_dofs();
  const int N = model.num_cables();
  const MeasuredRows measured = MeasuredRowsOf(model, sensors);
  const Eigen::MatrixXd& output = measured.position;  // the tension rows (0 for velocity)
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
        (output * all.col(i)).norm() * (model.input.transpose() * all.col(i)).norm() /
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
  plant.C = Eigen::MatrixXd::Zero(output.rows(), 2 * r);
  plant.C.leftCols(r) = output * phi * omega.cwiseInverse().asDiagonal();
  if (sensors.ee_velocity) plant.C.rightCols(r) = (measured.velocity * phi) / length_unit;
  Eigen::MatrixXd d = measured.length;
  for (int i : quasi_static) {
    d += (output * all.col(i)) * (all.col(i).transpose() * model.input) / omega2(i);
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
