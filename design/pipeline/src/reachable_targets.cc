// Phase 2a of DesignSchedule (design_phases.h): the targets capped at what the winches can reach.
// A derived or given floor is a request; on a robot whose EE-moving modes are barely controllable
// from the winches (long-span's 0.19 Hz swing, controllability 4e-4) no gains meet it, and a
// schedule that fails everywhere says nothing about what the tension feedback does give. Where a
// sample misses a target, its reach is measured by two syntheses at that sample (max-decay with
// a negligible damping floor, max-damping without a decay floor), each started from the sample's
// gains and never less stable than them (gain_synthesis.h), and the target is lowered to
// reach_margin × the least value reached. Samples that meet the targets cost nothing.
#include <algorithm>
#include <cmath>
#include <limits>

#include "cdpm/design/number_format.h"
#include "cdpm/design/parallel_for.h"
#include "design_phases.h"

namespace cdpm::detail {
namespace {

// The damping floor of the decay-reach run: the goal requires one > 0, and this one never binds
// on a stable closed loop's EE modes that matter (ζ 1e-9 is a 1e9 s time constant at 1 Hz).
constexpr double kNegligibleDampingFloor = 1e-9;

struct Reached {
  double value = -std::numeric_limits<double>::infinity();
  double mode_hz = 0.0;
  double participation = 0.0;
};

// The EE mode with the least decay (or damping) of figures, if they are strictly stable.
Reached Weakest(const ClosedLoopFigures& f, double participation_min, bool decay) {
  Reached out;
  if (!f.stable || f.num_ee_modes == 0) return out;
  double least = std::numeric_limits<double>::infinity();
  for (const ClosedLoopMode& mode : f.modes) {
    if (mode.ee_participation < participation_min) continue;
    const double v = decay ? mode.decay : mode.damping;
    if (v < least) least = v, out = {v, mode.frequency_hz, mode.ee_participation};
  }
  return out;
}

bool Misses(double value, double target) { return value < target * (1.0 - kTargetRelativeTolerance); }

}  // namespace

bool CapTargetsAtReach(DesignState* state) {
  DesignOptions& options = state->options;
  SynthesisOptions& synthesis = options.synthesis;
  if (!(options.reach_margin > 0.0)) return false;
  const double pi_min = synthesis.participation_min;
  const int count = state->plan.count;
  std::vector<int> missing;
  for (int k = 0; k < count; ++k) {
    const ClosedLoopFigures& f = state->results[k].figures;
    const Reached d = Weakest(f, pi_min, true), z = Weakest(f, pi_min, false);
    if (f.num_ee_modes > 0 && (Misses(d.value, synthesis.decay_min) || Misses(z.value, synthesis.damping_target))) {
      missing.push_back(k);
    }
  }
  if (missing.empty()) return false;
  // Two reach syntheses per sample that missed, independent (deterministic for any thread count).
  const int m = static_cast<int>(missing.size());
  std::vector<Reached> decay(m), damping(m);
  ParallelFor(2 * m, options.threads, [&](int task) {
    const int k = missing[task / 2];
    const bool for_decay = task % 2 == 0;
    SynthesisOptions o = state->SynthesisAt(k);
    o.goal = for_decay ? SynthesisGoal::kMaxDecay : SynthesisGoal::kMaxDamping;
    o.decay_min = 0.0;
    if (for_decay) o.damping_target = kNegligibleDampingFloor;
    const SynthesisResult r = SynthesizeGains(state->Linear(k), options.actuator, o, &state->results[k].gains);
    // The better of the reach run and the sample's own gains.
    const Reached own = Weakest(state->results[k].figures, pi_min, for_decay);
    const Reached run = Weakest(r.figures, pi_min, for_decay);
    (for_decay ? decay : damping)[task / 2] = run.value >= own.value ? run : own;
  });
  bool lowered = false;
  auto cap = [&](const char* name, bool for_decay, double* target,
                 const std::vector<Reached>& reached, const char* unit) {
    int least = -1, missed = 0;
    for (int i = 0; i < m; ++i) {
      const ClosedLoopFigures& f = state->results[missing[i]].figures;
      if (!Misses(Weakest(f, pi_min, for_decay).value, *target)) continue;
      ++missed;
      if (!std::isfinite(reached[i].value)) continue;  // unstable everywhere seen: no reach known
      if (least < 0 || reached[i].value < reached[least].value) least = i;
    }
    if (least < 0) return;
    const double capped = options.reach_margin * reached[least].value;
    if (!(capped < *target)) return;
    const int k = missing[least];
    ScheduleTargetCap record{name, *target, reached[least].value, options.reach_margin,
                             state->plan.times[k], reached[least].mode_hz,
                             reached[least].participation, missed};
    state->reach_caps.push_back(record);
    state->design.notes.push_back(
        std::string("targets: ") + name + " capped at the winches' reach: " +
        FormatSignificant(*target, 4) + " -> " + FormatSignificant(capped, 4) + unit + " = " +
        FormatSignificant(options.reach_margin, 3) + " x the " +
        FormatSignificant(reached[least].value, 4) + unit +
        " tension feedback reached at sample " + std::to_string(k) + " (t = " +
        TimeText(state->plan.times[k]) + " s)" +
        " (its weakest EE mode: " + FormatSignificant(reached[least].mode_hz, 4) + " Hz, EE participation " +
        FormatSignificant(reached[least].participation, 3) + "); " + std::to_string(missed) + " of " +
        std::to_string(count) + " samples missed " + FormatSignificant(*target, 4) + unit);
    *target = capped;
    lowered = true;
  };
  cap("decay_min", true, &synthesis.decay_min, decay, " 1/s");
  cap("damping_target", false, &synthesis.damping_target, damping, "");
  return lowered;
}

}  // namespace cdpm::detail
