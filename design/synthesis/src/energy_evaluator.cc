#include "energy_evaluator.h"

#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "cdpm/design/lyapunov.h"
#include "cdpm/runtime/demand.h"
#include "cdpm/runtime/input_error.h"

namespace cdpm::detail {

EnergyEvaluator::EnergyEvaluator(const LinearModel& model, const FirstOrderPlant& plant,
                                 const ActuatorModel& actuator, const VibrationWeights& weights,
                                 const Eigen::VectorXd& length_rate)
    : plant_(plant), actuator_(actuator), weights_(weights) {
  weights_.Validate();
  const int N = plant_.num_cables();
  const int np = plant_.num_states();
  const int n = model.num_dofs();
  if (length_rate.size() != 0 && length_rate.size() != N) {
    throw InputError("synthesis.nominal_length_rate: expected " + std::to_string(N) +
                     " entries (one per cable), got " + std::to_string(length_rate.size()));
  }
  if (!length_rate.allFinite()) {
    throw InputError("synthesis.nominal_length_rate: expected finite numbers [m/s]");
  }
  if (weights_.tension > 0.0 && actuator_.kind != ActuatorKind::kRate) {
    throw InputError("synthesis.vibration.tension = " + std::to_string(weights_.tension) +
                     ": the tension weight needs the rate actuator (with length ΔT depends on the gains)");
  }
  const int e = model.ee_num_dofs;  // 3: a point mass; 6: a platform's [Δp; Δθ]
  CDPM_DEMAND(np % 2 == 0 && (e == 3 || e == 6) && model.ee_dof >= 0 && model.ee_dof + e <= n);
  rows_ = CommandRowsOf(plant_, actuator_);
  num_states_ = ClosedLoopStateCount(0, N, actuator_) + np;
  const int r = np / 2;
  CDPM_DEMAND(plant_.displacement.rows() == n && plant_.displacement.cols() == np);
  CDPM_DEMAND(plant_.displacement.rightCols(r).cwiseAbs().maxCoeff() == 0.0);
  ee_ = plant_.displacement.middleRows(model.ee_dof, e);
  if (e == 6) ee_.bottomRows(3) *= weights_.rotation;  // w_θ Δθ [m]

  // Generalised forces M w of the directions with ωᵢ > 0.
  std::vector<Eigen::VectorXd> forces;
  std::vector<double> omega;
  const double impulse[3] = {weights_.impulse_x, weights_.impulse_y, weights_.impulse_z};
  for (int axis = 0; axis < 3; ++axis) {
    if (impulse[axis] <= 0.0) continue;
    forces.push_back(Eigen::VectorXd::Unit(n, model.ee_dof + axis));  // M · M⁻¹ e
    omega.push_back(impulse[axis]);
  }
  const double moment[3] = {weights_.moment_x, weights_.moment_y, weights_.moment_z};
  for (int axis = 0; e == 6 && axis < 3; ++axis) {
    if (moment[axis] <= 0.0) continue;
    forces.push_back(Eigen::VectorXd::Unit(n, model.ee_dof + 3 + axis));  // a moment on Δθ
    omega.push_back(moment[axis]);
  }
  if (weights_.start > 0.0 && length_rate.size() == N && length_rate.cwiseAbs().maxCoeff() > 0.0) {
    // The quasi-static velocity field ẋ* = K⁻¹ B L̇_nom (−K ẋ* + B L̇ = 0 along the equilibria).
    const Eigen::LDLT<Eigen::MatrixXd> stiffness(model.stiffness);
    CDPM_DEMAND(stiffness.info() == Eigen::Success);
    const Eigen::VectorXd velocity = stiffness.solve(model.input * length_rate);
    forces.push_back(model.mass * velocity);
    omega.push_back(weights_.start);
    start_column_ = static_cast<int>(forces.size()) - 1;
  }
  const Eigen::MatrixXd phi =
      plant_.displacement.leftCols(r) * plant_.A.topRightCorner(r, r);  // Δẋ = Φ v
  const Eigen::LDLT<Eigen::MatrixXd> metric(phi.transpose() * model.mass * phi);
  CDPM_DEMAND(metric.info() == Eigen::Success);
  x0_.setZero(num_states_, static_cast<int>(forces.size()));
  for (size_t i = 0; i < forces.size(); ++i) {
    x0_.col(i).segment(r, r) = std::sqrt(omega[i]) * metric.solve(phi.transpose() * forces[i]);
  }

  if (actuator_.kind == ActuatorKind::kRate) {
    tension_.setZero(plant_.C.rows(), num_states_);
    tension_.leftCols(np) = plant_.C;
    tension_.middleCols(rows_.length_state, N) = plant_.D;
  } else {
    tension_ = plant_.C;
  }
  // w_T ΔT on the start direction: the EE-end tensions (the first N measurements), which do not
  // depend on the gains for rate.
  if (weights_.tension > 0.0 && start_column_ >= 0) {
    const Eigen::MatrixXd ct = weights_.tension * tension_.topRows(N);
    start_tension_q_ = ct.transpose() * ct;
  }
}

Eigen::MatrixXd EnergyEvaluator::PerformanceOutput(const Eigen::MatrixXd& K_T,
                                                   const Eigen::VectorXd& K_L) const {
  const int N = plant_.num_cables();
  const int np = plant_.num_states();
  const double unit = plant_.length_unit;
  const int e = static_cast<int>(ee_.rows());
  if (actuator_.kind == ActuatorKind::kRate) {
    Eigen::MatrixXd cz = Eigen::MatrixXd::Zero(e + 2 * N, num_states_);
    cz.topLeftCorner(e, np) = ee_;
    Eigen::MatrixXd f = -K_T * tension_;
    f.middleCols(rows_.length_state, N).diagonal() -= K_L;
    cz.middleRows(e, N) = weights_.rate * unit * f;
    cz.block(e + N, rows_.length_state, N, N).diagonal().setConstant(weights_.offset * unit);
    return cz;
  }
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(N, N);
  const Eigen::MatrixXd h = (I + K_T * plant_.D).partialPivLu().solve(K_T);
  Eigen::MatrixXd cz(e + N, np);
  cz.topRows(e) = ee_;
  cz.bottomRows(N) = -std::hypot(weights_.rate, weights_.offset) * unit * (h * plant_.C);
  return cz;
}

bool EnergyEvaluator::Evaluate(const Eigen::MatrixXd& K_T, const Eigen::VectorXd& K_L, double* j,
                               Eigen::MatrixXd* dK_T, Eigen::VectorXd* dK_L) {
  const int N = plant_.num_cables();
  if (!AssembleClosedLoop(plant_, actuator_, K_T, K_L, &a_cl_) || !a_cl_.allFinite()) return false;
  const LyapunovSolver solver(a_cl_);
  if (!solver.ok()) return false;
  // Strict stability from the Schur form's diagonal (the eigenvalues).
  if (!(solver.eigenvalues().real().maxCoeff() < 0.0)) return false;
  const Eigen::MatrixXd cz = PerformanceOutput(K_T, K_L);
  Eigen::MatrixXd p;
  if (!solver.SolveObservability(cz.transpose() * cz, &p)) return false;
  *j = (x0_.transpose() * p * x0_).trace();
  // The start transient's tension energy: its own P_T (K-independent output), so that
  // J_T = x_sᵀ P_T x_s and dJ_T = 2 ⟨P_T S_s, dA⟩ with A S_s + S_s Aᵀ + x_s x_sᵀ = 0.
  const bool start_tension = start_tension_q_.size() > 0;
  Eigen::MatrixXd p_t;
  if (start_tension) {
    if (!solver.SolveObservability(start_tension_q_, &p_t)) return false;
    *j += x0_.col(start_column_).dot(p_t * x0_.col(start_column_));
  }
  if (!std::isfinite(*j)) return false;
  if (dK_T == nullptr && dK_L == nullptr) return true;
  Eigen::MatrixXd s;
  if (!solver.SolveControllability(x0_ * x0_.transpose(), &s)) return false;
  const double unit = plant_.length_unit;
  Eigen::MatrixXd ps = p * s;
  if (start_tension) {
    Eigen::MatrixXd s_start;
    const Eigen::VectorXd x_s = x0_.col(start_column_);
    if (!solver.SolveControllability(x_s * x_s.transpose(), &s_start)) return false;
    ps += p_t * s_start;
  }
  if (actuator_.kind == ActuatorKind::kRate) {
    const double wu = weights_.rate * unit;
    Eigen::MatrixXd df = 2.0 * rows_.factor * ps.middleRows(rows_.first_row, N);
    if (wu != 0.0) df += 2.0 * wu * (cz.middleRows(ee_.rows(), N) * s);  // cz rows = wu F
    if (dK_T != nullptr) *dK_T = -df * tension_.transpose();
    if (dK_L != nullptr) *dK_L = -df.middleCols(rows_.length_state, N).diagonal();
    return true;
  }
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(N, N);
  const Eigen::PartialPivLU<Eigen::MatrixXd> i_gd(I + K_T * plant_.D);
  const int m = static_cast<int>(plant_.D.rows());  // measurements
  const Eigen::PartialPivLU<Eigen::MatrixXd> i_dg(Eigen::MatrixXd::Identity(m, m) + plant_.D * K_T);
  const Eigen::MatrixXd h = i_gd.solve(K_T);
  const double w = (weights_.rate * weights_.rate + weights_.offset * weights_.offset) * unit * unit;
  const Eigen::MatrixXd cs = plant_.C * s;  // N × n_p
  const Eigen::MatrixXd dh =
      -2.0 * plant_.B.transpose() * ps * plant_.C.transpose() + 2.0 * w * h * cs * plant_.C.transpose();
  // dJ/dG = (I + G D)⁻ᵀ dJ/dH (I + D G)⁻ᵀ.
  const Eigen::MatrixXd left = i_gd.transpose().solve(dh);
  if (dK_T != nullptr) *dK_T = i_dg.solve(left.transpose()).transpose();
  if (dK_L != nullptr) dK_L->setZero(N);
  return true;
}

}  // namespace cdpm::detail
