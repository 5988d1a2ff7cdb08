// Phases 0–2 of DesignSchedule (design_phases.h): the structural damping, the nominal points,
// and the first gains at every sample.
#include "cdpm/design/design_targets.h"
#include "cdpm/design/modal_analysis.h"
#include "cdpm/design/number_format.h"
#include "cdpm/design/parallel_for.h"
#include "cdpm/design/trajectory_target.h"
#include "design_phases.h"

namespace cdpm::detail {
namespace {

NominalPoint NominalAt(const DesignState& state, double t, const std::string& label) {
  const ScheduleDesign& design = state.design;
  return state.model.Compute(TrajectoryTarget(state.trajectory, t, state.model.robot()), state.options.ik,
                             StructuralDamping{design.structural_alpha, design.structural_beta},
                             label);
}

// Synthesis warm-started from `start`; if that run is not usable, also from the synthesis' own
// start, keeping the better (deterministic: both depend only on this sample and `start`).
SynthesisResult SolveSample(const DesignState& state, int k, const Gains* start) {
  const DesignOptions& options = state.options;
  const LinearModel& model = state.Linear(k);
  const SynthesisOptions synthesis = state.SynthesisAt(k);
  SynthesisResult result = SynthesizeGains(model, options.actuator, synthesis, start);
  if (start != nullptr && !Usable(result)) {
    SynthesisResult cold = SynthesizeGains(model, options.actuator, synthesis, nullptr);
    cold.iterations += result.iterations;
    if (Better(synthesis, model, cold, result)) return cold;
  }
  return result;
}

// L̇_nom at every sample: the difference quotient of the nominal lengths at the evaluation points
// next to it (PointsBetween, a fifth of the sample spacing away), central where the sample has
// a neighbour on both sides (periodic: always), one-sided at an open end.
std::vector<Eigen::VectorXd> NominalLengthRates(const DesignState& state) {
  const SamplePlan& plan = state.plan;
  const int count = plan.count;
  std::vector<int> first(count, -1), last(count, -1);  // between points of interval k
  for (int i = 0; i < plan.num_between(); ++i) {
    const int k = plan.interval_of[i];
    if (first[k] < 0) first[k] = i;
    last[k] = i;
  }
  std::vector<Eigen::VectorXd> rates(count);
  for (int k = 0; k < count; ++k) {
    const double t = plan.times[k];
    const int before_interval = k > 0 ? k - 1 : (plan.periodic ? count - 1 : -1);
    const int after = first[k];
    const int before = before_interval >= 0 ? last[before_interval] : -1;
    Eigen::VectorXd L_after = state.nominal[k].equilibrium.L, L_before = L_after;
    double t_after = t, t_before = t;
    if (after >= 0) {
      L_after = state.between_nominal[after].equilibrium.L;
      t_after = plan.between_times[after];
    }
    if (before >= 0) {
      L_before = state.between_nominal[before].equilibrium.L;
      t_before = plan.between_times[before];
      if (t_before > t) t_before -= plan.duration;  // the periodic wrap
    }
    const double dt = t_after - t_before;
    rates[k] = dt > 0.0 ? Eigen::VectorXd((L_after - L_before) / dt)
                        : Eigen::VectorXd::Zero(state.nominal[k].equilibrium.L.size());
  }
  return rates;
}

}  // namespace

void ChooseStructuralDamping(DesignState* state) {
  const RobotDescription& robot = state->model.robot();
  const DesignOptions& options = state->options;
  ScheduleDesign& design = state->design;
  design.structural_alpha = robot.rayleigh_alpha;
  design.structural_beta = robot.rayleigh_beta;
  state->structural_damping = "robot";
  if (options.structural_beta) {
    design.structural_beta = *options.structural_beta;
    state->structural_damping = "given";
  } else if (robot.rayleigh_alpha == 0.0 && robot.rayleigh_beta == 0.0 &&
             options.actuator.kind == ActuatorKind::kRate) {
    design.structural_beta = kAssumedStructuralBeta;
    design.structural_damping_assumed = true;
    state->structural_damping = "assumed";
    design.notes.push_back(
        "structural damping: the robot has none; assuming Rayleigh beta = " +
        FormatShortest(kAssumedStructuralBeta) +
        " s (without it the axial FE modes cannot be strictly stable under rate feedback, "
        "docs/model.md §6); recorded in the schedule's provenance");
  } else if (design.structural_alpha == 0.0 && design.structural_beta == 0.0) {
    state->structural_damping = "none";
    design.notes.push_back(
        "structural damping: none (length actuator): the closed-loop eigenvalues then sum to "
        "zero whatever the gains (docs/model.md §5), so strict stability is impossible; "
        "state the cables' damping with --beta or in the robot file");
  }
}

// Every sample and every time between samples, independent; a time found in `known` is copied
// from there (the same point: NominalAt depends on the time alone).
void ComputeNominals(DesignState* state, const std::map<double, NominalPoint>* known) {
  const SamplePlan& plan = state->plan;
  const int count = plan.count, num_between = plan.num_between();
  state->nominal.assign(count, NominalPoint());
  state->between_nominal.assign(num_between, NominalPoint());
  state->between_figures.Reset(num_between);  // its figures belong to the points replaced here
  state->progress.Start("nominal", count + num_between);
  ParallelFor(count + num_between, state->options.threads, [&](int task) {
    const bool between = task >= count;
    const int k = between ? task - count : task;
    const double t = between ? plan.between_times[k] : plan.times[k];
    NominalPoint& out = between ? state->between_nominal[k] : state->nominal[k];
    const auto reused = known != nullptr ? known->find(t) : std::map<double, NominalPoint>::const_iterator();
    if (known != nullptr && reused != known->end()) {
      out = reused->second;
    } else {
      const std::string label = between ? BetweenLabel(plan, k) : SampleLabel(k, t);
      out = NominalAt(*state, t, label);
    }
    state->progress.Tick();
  });
  state->length_rates = NominalLengthRates(*state);
}

// The open-loop modes of every sample (independent), then the rules of design_targets.h.
void ChooseTargets(DesignState* state) {
  DesignOptions& options = state->options;
  if (!options.derive_participation_min && !options.derive_decay_min) return;
  const int count = state->plan.count;
  std::vector<Modes> modes(count);
  ParallelFor(count, options.threads, [&](int k) { modes[k] = ComputeModes(state->Linear(k)); });
  SynthesisOptions& synthesis = options.synthesis;
  const DerivedTargets derived =
      DeriveTargets(modes, state->plan.times,
                    options.derive_participation_min ? std::nullopt
                                                     : std::optional<double>(synthesis.participation_min));
  if (options.derive_participation_min) {
    synthesis.participation_min = derived.participation_min;
    state->design.notes.push_back("targets: " + derived.participation_reason);
  }
  if (options.derive_decay_min) {
    synthesis.decay_min = derived.decay_min;
    state->design.notes.push_back("targets: " + derived.decay_reason);
  }
}

// Every sample independently.
void RunBaseline(DesignState* state) {
  const DesignOptions& options = state->options;
  const int count = state->plan.count;
  state->results.assign(count, SynthesisResult());
  state->progress.Start("synthesis", count);
  const double leak = options.actuator.kind == ActuatorKind::kRate ? options.baseline_leak : 0.0;
  ParallelFor(count, options.threads, [&](int k) {
    state->results[k] =
        ScanDecentralizedGain(state->Linear(k), options.actuator, options.synthesis, leak);
    state->progress.Tick();
  });
}

// The anchor, then its chains in parallel.
void RunChains(DesignState* state) {
  const DesignOptions& options = state->options;
  const int count = state->plan.count;
  std::vector<SynthesisResult>& results = state->results;
  results.assign(count, SynthesisResult());
  state->progress.Start("synthesis", count);
  const ChainPlan chains = MakeChainPlan(count, state->plan.periodic);
  results[chains.anchor] = SolveSample(*state, chains.anchor, nullptr);
  state->progress.Tick();
  ParallelFor(static_cast<int>(chains.chains.size()), options.threads, [&](int c) {
    int previous = chains.anchor;
    for (int k : chains.chains[c]) {
      results[k] = SolveSample(*state, k, &results[previous].gains);
      // A failed sample does not break the chain: the next starts from the last usable one.
      if (Usable(results[k])) previous = k;
      state->progress.Tick();
    }
  });
}

}  // namespace cdpm::detail
