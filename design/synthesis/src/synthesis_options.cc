// SynthesisOptions (gain_synthesis.h): validation, status and enum names.
#include <cmath>
#include <sstream>
#include <string>

#include "cdpm/design/enum_names.h"
#include "cdpm/design/gain_synthesis.h"
#include "cdpm/runtime/input_error.h"
#include "synthesis_option_check.h"

namespace cdpm {

namespace detail {

void RequireSynthesisOption(bool ok, const char* field, double value, const char* rule) {
  if (ok) return;
  std::ostringstream out;
  out << "synthesis." << field << " = " << value << ": " << rule;
  throw InputError(out.str());
}

}  // namespace detail

using detail::RequireSynthesisOption;

void SynthesisOptions::Validate() const {
  auto finite = [](double x) { return std::isfinite(x); };
  RequireSynthesisOption(
      finite(participation_min) && participation_min > 0.0 && participation_min <= 1.0,
      "participation_min", participation_min, "must be in (0, 1]");
  RequireSynthesisOption(finite(decay_min) && decay_min >= 0.0, "decay_min", decay_min,
                         "must be >= 0 [1/s]");
  RequireSynthesisOption(finite(damping_target) && damping_target > 0.0 && damping_target <= 1.0,
                         "damping_target", damping_target, "must be in (0, 1]");
  RequireSynthesisOption(finite(stability_margin) && stability_margin >= 0.0, "stability_margin",
                         stability_margin, "must be >= 0 [1/s]");
  RequireSynthesisOption(finite(gain_bound) && gain_bound > 0.0, "gain_bound", gain_bound,
                         "must be > 0");
  RequireSynthesisOption(finite(leak_min) && leak_min >= 0.0, "leak_min", leak_min,
                         "must be >= 0 [1/s]");
  RequireSynthesisOption(finite(leak_max) && leak_max >= leak_min, "leak_max", leak_max,
                         "must be finite and >= leak_min");
  RequireSynthesisOption(finite(tie_tolerance) && tie_tolerance >= 0.0, "tie_tolerance",
                         tie_tolerance, "must be >= 0");
  RequireSynthesisOption(finite(vibration_continuity) && vibration_continuity >= 0.0,
                         "vibration_continuity", vibration_continuity, "must be >= 0");
  RequireSynthesisOption(max_iterations >= 1, "max_iterations", max_iterations, "must be >= 1");
  RequireSynthesisOption(finite(tolerance) && tolerance > 0.0 && tolerance < 1.0, "tolerance",
                         tolerance, "must be in (0, 1)");
  RequireSynthesisOption(finite(modal_cutoff_hz) && modal_cutoff_hz >= 0.0, "modal_cutoff_hz",
                         modal_cutoff_hz, "must be >= 0 [Hz] (0: full model)");
  RequireSynthesisOption(finite(modal_coupling_min) && modal_coupling_min >= 0.0,
                         "modal_coupling_min", modal_coupling_min, "must be >= 0");
  if (!sensors.ee_tension) {
    throw InputError("synthesis.sensors = " + sensors.ListName() +
                     ": must include ee-tension (every sensor set measures the EE-end tensions)");
  }
  vibration.Validate();
  if (!nominal_length_rate.allFinite()) {
    throw InputError("synthesis.nominal_length_rate: expected finite numbers [m/s]");
  }
}

const char* ToString(SynthesisStatus status) {
  switch (status) {
    case SynthesisStatus::kConverged: return "converged";
    case SynthesisStatus::kMaxIterations: return "max-iterations";
    case SynthesisStatus::kInfeasible: return "infeasible";
    case SynthesisStatus::kFailed: return "failed";
  }
  return "?";
}

const char* SynthesisGoalName(SynthesisGoal goal) {
  switch (goal) {
    case SynthesisGoal::kMaxDamping: return "max-damping";
    case SynthesisGoal::kMaxDecay: return "max-decay";
    case SynthesisGoal::kMinEffort: return "min-effort";
    case SynthesisGoal::kMinVibration: return "min-vibration";
  }
  return "?";
}

const char* SolverBackendName(SolverBackend solver) {
  return solver == SolverBackend::kIpopt ? "ipopt" : "nlopt";
}

const char* GainStructureName(GainStructure structure) {
  return structure == GainStructure::kFull ? "full" : "diagonal";
}

bool SynthesisGoalFromName(const std::string& name, SynthesisGoal* out) {
  return EnumFromName(name, {SynthesisGoal::kMaxDamping, SynthesisGoal::kMaxDecay, SynthesisGoal::kMinEffort,
                       SynthesisGoal::kMinVibration},
                      &SynthesisGoalName, out);
}

bool SolverBackendFromName(const std::string& name, SolverBackend* out) {
  return EnumFromName(name, {SolverBackend::kIpopt, SolverBackend::kNlopt}, &SolverBackendName, out);
}

bool GainStructureFromName(const std::string& name, GainStructure* out) {
  return EnumFromName(name, {GainStructure::kFull, GainStructure::kDiagonal}, &GainStructureName, out);
}

}  // namespace cdpm
