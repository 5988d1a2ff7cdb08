#pragma once
// Undamped modes of a linear model: K φ = ω² M φ (generalised symmetric eigenproblem).
#include <Eigen/Core>

#include "cdpm/design/linear_model.h"

namespace cdpm {

struct Modes {
  // ω/(2π), ascending [Hz], ndof entries; a negative eigenvalue (an unstable equilibrium) gives
  // −sqrt(−ω²)/(2π).
  Eigen::VectorXd frequencies_hz;
  Eigen::MatrixXd shapes;            // ndof × ndof, column j: mode j, mass-normalised (φᵀMφ = 1)
  Eigen::VectorXd ee_participation;  // π of every mode (ee_participation.h), in [0, 1]
  // A rigid platform's rotational share of every mode (EeRotationalParticipation); empty for a
  // point-mass EE.
  Eigen::VectorXd ee_participation_rotational;
};

// A diagonal M uses M^{-1/2} K M^{-1/2} and a symmetric solver; otherwise the generalised one.
Modes ComputeModes(const LinearModel& model);

}  // namespace cdpm
