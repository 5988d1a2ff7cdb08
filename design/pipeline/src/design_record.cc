// Phase 7 of DesignSchedule (design_phases.h): the provenance and the design record.
#include "design_record.h"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <nlohmann/json.hpp>

#include "cdpm/design/number_format.h"
#include "cdpm/design/version.h"
#include "design_phases.h"

namespace cdpm {

std::string IsoDateUtc(std::time_t t) {
  std::tm utc{};
  gmtime_r(&t, &utc);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return buffer;
}

namespace detail {
ScheduleDesignRecord MakeDesignRecord(const Trajectory& trajectory, IkMethod ik, int samples,
                                      const std::string& goal, GainStructure structure,
                                      const SynthesisOptions& targets,
                                      const std::string& structural_damping) {
  ScheduleDesignRecord record;
  record.trajectory_json = nlohmann::json::parse(trajectory.ToJson()).dump();
  record.ik = IkMethodName(ik);
  record.goal = goal;
  record.structure = GainStructureName(structure);
  record.samples = samples;
  record.damping_target = targets.damping_target;
  record.decay_min = targets.decay_min;
  record.participation_min = targets.participation_min;
  record.gain_bound = targets.gain_bound;
  record.structural_damping = structural_damping;
  if (goal == SynthesisGoalName(SynthesisGoal::kMinVibration)) {
    const VibrationWeights& w = targets.vibration;
    ScheduleVibrationWeights& out = record.vibration.emplace();
    out.rate_weight = w.rate;
    out.offset_weight = w.offset;
    out.impulse_weights[0] = w.impulse_x;
    out.impulse_weights[1] = w.impulse_y;
    out.impulse_weights[2] = w.impulse_z;
    out.start_weight = w.start;
    out.tension_weight = w.tension;
    out.continuity = targets.vibration_continuity;
  }
  return record;
}

// Extras keep only what the record does not hold: the baseline's leak and the figures between
// samples (min-vibration's continuity weight and largest repair margin are design.vibration's).
void FillProvenance(DesignState* state) {
  const DesignOptions& options = state->options;
  const SynthesisOptions& synthesis = options.synthesis;
  ScheduleDesign& design = state->design;
  ScheduleProvenance& prov = design.schedule.provenance;
  prov.goal = options.baseline ? "baseline" : SynthesisGoalName(synthesis.goal);
  prov.solver = options.baseline ? "scan" : SolverBackendName(synthesis.solver);
  prov.tool_version = std::string("cdpm-design ") + ToolVersion();
  prov.date = options.date.empty() ? IsoDateUtc(std::time(nullptr)) : options.date;
  prov.structural_alpha = design.structural_alpha;
  prov.structural_beta = design.structural_beta;
  prov.elements_per_cable = state->model.elements_per_cable();
  // The requested K (it reproduces the design): samples RefineSamples inserted come on top.
  design.schedule.design = MakeDesignRecord(state->trajectory, options.ik, options.samples,
                                            prov.goal, synthesis.structure, synthesis,
                                            state->structural_damping);
  design.schedule.design->reach_caps = state->reach_caps;
  if (design.schedule.design->vibration) {
    double repair_margin = 0.0;
    for (double m : state->repair_margin) repair_margin = std::max(repair_margin, m);
    design.schedule.design->vibration->repair_damping_margin_max = repair_margin;
  }
  auto& extras = prov.extras;
  if (options.baseline) extras["baseline_leak"] = FormatShortest(options.baseline_leak);
  double mid_min_damping = 1.0, mid_abscissa = -INFINITY;
  for (const MidpointCheck& mid : design.midpoints) {
    mid_min_damping = std::min(mid_min_damping, mid.figures.min_ee_damping);
    mid_abscissa = std::max(mid_abscissa, mid.figures.spectral_abscissa);
  }
  extras["between_samples_min_ee_damping"] = FormatShortest(mid_min_damping);
  extras["between_samples_spectral_abscissa"] = FormatShortest(mid_abscissa);
}

}  // namespace detail
}  // namespace cdpm
