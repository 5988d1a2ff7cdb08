#pragma once
// The EE-mode threshold π_min and the decay floor σ_min of a schedule design, derived from the
// robot's open-loop modes at the samples instead of the paper case's constants
// (docs/synthesis.md "Targets that scale with the robot"; docs/model.md §6–7).
#include <optional>
#include <string>
#include <vector>

#include "cdpm/design/modal_analysis.h"

namespace cdpm {

// The paper case's values, which the rules below return unchanged on it.
constexpr double kDefaultParticipationMin = 0.2;  // π_min [-]
constexpr double kDefaultDecayMin = 0.5;          // σ_min [1/s]: EE time constant 2 s at most
// σ_min is at most this fraction of the slowest open-loop EE mode's angular frequency ω_min
// [rad/s]: the decay a mode of damping 0.1 has at that frequency.
constexpr double kDecayPerAngularFrequency = 0.1;

struct DerivedTargets {
  double participation_min = kDefaultParticipationMin;  // π_min [-]
  double decay_min = kDefaultDecayMin;                  // σ_min [1/s]
  std::string participation_reason;  // one line: the rule's figures, naming the sample
  std::string decay_reason;          // one line
};

// Rules, over the open-loop modes of every sample (`modes[k]` at time `times[k]` [s]):
//   π_min = min(kDefaultParticipationMin, ½ · min_k max_j π_kj): every sample has an open-loop
//           mode of at least twice π_min, so every sample has EE modes with room for the closed
//           loop to change their shapes;
//   σ_min = min(kDefaultDecayMin, kDecayPerAngularFrequency · ω_min), ω_min = 2π × the lowest
//           frequency among the modes with π >= π_min over all samples.
// A given `participation_min` replaces the first rule (the reason then says so).
// Throws InputError "trajectory at t = 2.5 s (sample 10): no open-loop mode moves the EE ..." when
// a sample has no mode with π > 0, or its slowest EE mode is not a vibration (ω <= 0). Demands
// modes.size() == times.size() >= 1.
DerivedTargets DeriveTargets(const std::vector<Modes>& modes, const std::vector<double>& times,
                             std::optional<double> participation_min = std::nullopt);

}  // namespace cdpm
