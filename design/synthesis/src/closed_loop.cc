#include "cdpm/design/closed_loop.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>


#include "cdpm/design/ee_participation.h"
#include "cdpm/runtime/demand.h"
#include "cdpm/runtime/input_error.h"
#include "first_order_plant.h"
#include "real_eigen_solver.h"
#include "spectrum.h"

namespace cdpm {

void ActuatorModel::Validate() const {
  if (!std::isfinite(winch_lag) || winch_lag < 0.0) {
    std::ostringstream out;
    out << "actuator.winch_lag = " << winch_lag << ": must be a finite number >= 0 [s]";
    throw InputError(out.str());
  }
  if (kind == ActuatorKind::kLength && winch_lag > 0.0) {
    std::ostringstream out;
    out << "actuator.winch_lag = " << winch_lag << ": must be 0 for the length actuator";
    throw InputError(out.str());
  }
}

int ClosedLoopStateCount(int num_dofs, int num_cables, const ActuatorModel& actuator) {
  if (actuator.kind == ActuatorKind::kLength) return 2 * num_dofs;
  return 2 * num_dofs + (actuator.winch_lag > 0.0 ? 2 : 1) * num_cables;
}

int NumMeasurements(const SensorSet& sensors, int num_cables, int velocity_rows) {
  if (!sensors.ee_tension) {
    throw InputError("sensors: " + sensors.Name() +
                     " has no EE-end tensions; every sensor set measures them (ee-tension)");
  }
  CDPM_DEMAND(velocity_rows == 3 || velocity_rows == 6);
  return num_cables * (sensors.anchor_tension ? 2 : 1) + (sensors.ee_velocity ? velocity_rows : 0);
}

Eigen::MatrixXd Gains::Stacked() const {
  if (K_A.size() == 0 && K_V.size() == 0) return K_T;
  const int N = num_cables();
  Eigen::MatrixXd stacked(N, K_T.cols() + K_A.cols() + K_V.cols());
  stacked.leftCols(K_T.cols()) = K_T;
  if (K_A.size() > 0) stacked.middleCols(K_T.cols(), K_A.cols()) = K_A;
  if (K_V.size() > 0) stacked.rightCols(K_V.cols()) = K_V;
  return stacked;
}

void UnstackGains(const SensorSet& sensors, const Eigen::MatrixXd& stacked, Gains* gains) {
  const int N = static_cast<int>(stacked.rows());
  const int tension_cols = NumMeasurements(sensors, N) - (sensors.ee_velocity ? 3 : 0);
  const int velocity_cols = static_cast<int>(stacked.cols()) - tension_cols;  // 3 or 6 (twist)
  CDPM_DEMAND(velocity_cols == (sensors.ee_velocity ? 3 : 0) ||
              (sensors.ee_velocity && velocity_cols == 6));
  gains->K_T = stacked.leftCols(N);
  gains->K_A.resize(0, 0);
  gains->K_V.resize(0, 0);
  if (sensors.anchor_tension) gains->K_A = stacked.middleCols(N, N);
  if (sensors.ee_velocity) gains->K_V = stacked.rightCols(velocity_cols);
}

void Gains::Validate(int N, const char* where, int velocity_rows) const {
  auto fail = [&](const std::string& what) {
    throw InputError(std::string(where) + "." + what);
  };
  auto require_finite = [&](const Eigen::MatrixXd& m, const char* name) {
    for (int i = 0; i < m.rows(); ++i) {
      for (int j = 0; j < m.cols(); ++j) {
        if (!std::isfinite(m(i, j))) {
          fail(std::string(name) + "[" + std::to_string(i) + "][" + std::to_string(j) +
               "]: not a finite number");
        }
      }
    }
  };
  auto require_shape = [&](const Eigen::MatrixXd& m, const char* name, int cols) {
    if (m.rows() != N || m.cols() != cols) {
      fail(std::string(name) + ": expected " + std::to_string(N) + " × " + std::to_string(cols) +
           ", got " + std::to_string(m.rows()) + " × " + std::to_string(m.cols()));
    }
  };
  require_shape(K_T, "K_T", N);
  if (K_L.size() != N) {
    fail("K_L: expected " + std::to_string(N) + " entries, got " + std::to_string(K_L.size()));
  }
  require_finite(K_T, "K_T");
  for (int i = 0; i < N; ++i) {
    if (!std::isfinite(K_L(i))) fail("K_L[" + std::to_string(i) + "]: not a finite number");
  }
  if (K_A.size() != 0 || K_A.rows() != 0) {
    require_shape(K_A, "K_A", N);
    require_finite(K_A, "K_A");
  }
  if (K_V.size() != 0 || K_V.rows() != 0) {
    // 3 columns (a point mass's velocity) or 6 (a platform's twist [v; ω], docs/synthesis.md).
    require_shape(K_V, "K_V", velocity_rows > 0 ? velocity_rows : K_V.cols() == 6 ? 6 : 3);
    require_finite(K_V, "K_V");
  }
}

Eigen::MatrixXd ClosedLoopMatrix(const LinearModel& model, const ActuatorModel& actuator,
                                 const Gains& gains) {
  actuator.Validate();
  gains.Validate(model.num_cables(), "gains", model.ee_num_dofs);
  Eigen::MatrixXd a_cl;
  if (!detail::AssembleClosedLoop(detail::PhysicalPlant(model, gains.sensors()), actuator,
                                  gains.Stacked(), gains.K_L, &a_cl)) {
    throw InputError("gains.K_T: I + K_T D is singular (length actuator), no closed loop");
  }
  return a_cl;
}

ClosedLoopFigures AnalyzeClosedLoop(const LinearModel& model, const ActuatorModel& actuator,
                                    const Gains& gains, double participation_min) {
  const Eigen::MatrixXd a_cl = ClosedLoopMatrix(model, actuator, gains);
  detail::RealEigenSolver eigen;  // Eigen::EigenSolver's results, faster (real_eigen_solver.h)
  CDPM_DEMAND(eigen.Compute(a_cl, /*compute_vectors=*/true));
  const Eigen::VectorXcd lambda = eigen.eigenvalues();
  const Eigen::MatrixXcd vectors = eigen.eigenvectors();
  const int n = model.num_dofs();

  ClosedLoopFigures figures;
  figures.min_ee_damping = 1.0;
  figures.min_ee_decay = std::numeric_limits<double>::infinity();
  figures.spectral_abscissa = -std::numeric_limits<double>::infinity();
  for (int k = 0; k < lambda.size(); ++k) {
    figures.spectral_abscissa = std::max(figures.spectral_abscissa, lambda(k).real());
    if (lambda(k).imag() < 0.0) continue;  // its conjugate is listed
    ClosedLoopMode mode;
    mode.eigenvalue = lambda(k);
    const double magnitude = std::abs(lambda(k));
    mode.decay = -lambda(k).real();
    mode.damping = magnitude > 0.0 ? mode.decay / magnitude : 0.0;
    mode.frequency_hz = lambda(k).imag() / (2.0 * M_PI);
    const double winch = actuator.kind == ActuatorKind::kRate
                             ? vectors.col(k).segment(2 * n, model.num_cables()).norm()
                             : 0.0;
    mode.ee_participation = detail::ModeParticipation(model, vectors.col(k).head(n), winch);
    mode.is_ee_mode = mode.ee_participation >= participation_min;
    if (mode.is_ee_mode) {
      ++figures.num_ee_modes;
      figures.min_ee_damping = std::min(figures.min_ee_damping, mode.damping);
      figures.min_ee_decay = std::min(figures.min_ee_decay, mode.decay);
    }
    figures.modes.push_back(mode);
  }
  figures.stable = figures.spectral_abscissa < 0.0;
  std::sort(figures.modes.begin(), figures.modes.end(),
            [](const ClosedLoopMode& a, const ClosedLoopMode& b) {
              return std::abs(a.eigenvalue) < std::abs(b.eigenvalue);
            });
  return figures;
}

}  // namespace cdpm
