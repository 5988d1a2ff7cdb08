#pragma once
// The synthesis' setup: the configuration of a run, the goal's constraints on the checked
// figures, and the conversion between physical gains and
// the optimiser's packed vector in the plant's normalised units (k̂_T = K_T · d_ref,
// gain_synthesis.h; the EE velocity's columns unscaled, first_order_plant.h).
#include <Eigen/Core>
#include <string>

#include "cdpm/design/actuator_model.h"
#include "cdpm/design/closed_loop.h"
#include "cdpm/design/gain_synthesis.h"
#include "cdpm/design/gains.h"
#include "cdpm/design/linear_model.h"
#include "synthesis_problem.h"

namespace cdpm::detail {

// Independent-check tolerance on the floors (the optimiser meets them to 1e-8 on its model;
// this absorbs the modal truncation's error before the full model is used).
constexpr double kCheckTolerance = 1e-6;

// Everything a run needs about the configuration, in the plant's normalised units.
struct Setup {
  const LinearModel& model;
  ActuatorModel actuator;
  SynthesisOptions options;
  double d_ref = 1.0;
  GainLayout layout;
  // Per column of the stacked gain: k̂ = K · column_scale (d_ref for the tension columns, 1 for
  // the EE velocity's, whose plant rows are scaled instead; first_order_plant.h).
  Eigen::VectorXd column_scale;
};

// Validates the options and the actuator.
Setup MakeSetup(const LinearModel& model, const ActuatorModel& actuator, const SynthesisOptions& options);
// The physical gains of a packed k.
Gains ToPhysical(const Setup& setup, const Eigen::VectorXd& k);
// The packed k of physical gains; blocks of the sensor set the gains lack start at 0.
Eigen::VectorXd FromPhysical(const Setup& setup, const Gains& gains);
// The decentralised gain g·I on the EE-end tensions (plant units), nothing on the other sensors.
Eigen::MatrixXd Decentralized(const GainLayout& layout, double g);

// The constraints of the goal, checked on the independent full-model figures: every violated
// one, "; "-separated; empty if all are met.
std::string Violation(const SynthesisOptions& options, const ClosedLoopFigures& figures);
// The figures in one line, for messages.
std::string FiguresText(const ClosedLoopFigures& figures);

}  // namespace cdpm::detail
