#include "cdpm/design/closed_loop.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include <Eigen/Eigenvalues>

#include "cdpm/design/ee_participation.h"
#include "cdpm/runtime/demand.h"
#include "cdpm/runtime/input_error.h"
#include "first_order_plant.h"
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

void Gains::Validate(int N, const char* where) const {
  auto fail = [&](const std::string& what) {
    throw InputError(std::string(where) + "." + what);
  };
  if (K_T.rows() != N || K_T.cols() != N) {
    fail("K_T: expected " + std::to_string(N) + " × " + std::to_string(N) + ", got " +
         std::to_string(K_T.rows()) + " × " + std::to_string(K_T.cols()));
  }
  if (K_L.size() != N) {
    fail("K_L: expected " + std::to_string(N) + " entries, got " + std::to_string(K_L.size()));
  }
  for (int i = 0; i < N; ++i) {
    for (int j = 0; j < N; ++j) {
      if (!std::isfinite(K_T(i, j))) {
        fail("K_T[" + std::to_string(i) + "][" + std::to_string(j) + "]: not a finite number");
      }
    }
    if (!std::isfinite(K_L(i))) fail("K_L[" + std::to_string(i) + "]: not a finite number");
  }
}

Eigen::MatrixXd ClosedLoopMatrix(const LinearModel& model, const ActuatorModel& actuator,
                                 const Gains& gains) {
  actuator.Validate();
  gains.Validate(model.num_cables());
  Eigen::MatrixXd a_cl;
  if (!detail::AssembleClosedLoop(detail::PhysicalPlant(model), actuator, gains.K_T, gains.K_L,
                                  &a_cl)) {
    throw InputError("gains.K_T: I + K_T D is singular (length actuator), no closed loop");
  }
  return a_cl;
}

ClosedLoopFigures AnalyzeClosedLoop(const LinearModel& model, const ActuatorModel& actuator,
                                    const Gains& gains, double participation_min) {
  const Eigen::MatrixXd a_cl = ClosedLoopMatrix(model, actuator, gains);
  const Eigen::EigenSolver<Eigen::MatrixXd> eigen(a_cl, /*computeEigenvectors=*/true);
  CDPM_DEMAND(eigen.info() == Eigen::Success);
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
