#pragma once
// The decentralised gain scan: K_T = g·I (plant units), K_L = leak·1 fixed, g searched on a
// log-spaced grid over both signs and refined (golden section, or bisection on the feasibility
// boundary for min-effort). The baseline design, and the optimiser's start (gain_synthesis.cc).
#include <limits>

#include "energy_evaluator.h"
#include "spectrum.h"
#include "synthesis_setup.h"

namespace cdpm::detail {

// Merit: the goal's figure where the constraints hold, minus the violation (shifted below any
// feasible merit).
struct ScanOutcome {
  double g = 0.0;
  double merit = -std::numeric_limits<double>::infinity();
  bool feasible = false;
  int evaluations = 0;
};

// energy: min-vibration's J on the spectrum's plant (null for the other goals).
ScanOutcome ScanDecentralized(const Setup& setup, Spectrum* spectrum, EnergyEvaluator* energy, double leak);

}  // namespace cdpm::detail
