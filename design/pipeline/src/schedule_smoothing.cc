// Phase 3 of DesignSchedule (design_phases.h): smoothing, in colours. The samples of one colour
// have no neighbour of that colour, so a colour is re-solved in parallel against fixed neighbours
// (SamplePlan::Colour). Deterministic: the colours depend on K alone.
#include <chrono>
#include <cmath>

#include "cdpm/design/parallel_for.h"
#include "design_phases.h"

namespace cdpm::detail {
namespace {

Gains Mean(const Gains& a, const Gains& b) {
  Gains mean{0.5 * (a.K_T + b.K_T), 0.5 * (a.K_L + b.K_L)};
  if (a.K_A.size() > 0) mean.K_A = 0.5 * (a.K_A + b.K_A);  // the sensor set's blocks (gains.h)
  if (a.K_V.size() > 0) mean.K_V = 0.5 * (a.K_V + b.K_V);
  return mean;
}

// Re-solves the samples of one colour that are rough (warm start: the neighbours' mean) or
// whose neighbour reaches a better goal value (warm start: that neighbour's gains, so a better
// branch spreads), and keeps a new solution when it is valid and either better by more than
// smoothing_max_loss, or no worse by more than that and smoother.
bool SmoothColour(DesignState* state, int pass, int colour) {
  const auto start_time = std::chrono::steady_clock::now();
  ScheduleDesign::ResolveRound round;
  round.phase = "smoothing";
  round.pass = pass;
  round.colour = colour;
  const SamplePlan& plan = state->plan;
  const DesignOptions& options = state->options;
  std::vector<SynthesisResult>& results = state->results;
  const int count = plan.count;
  std::vector<Eigen::VectorXd> g(count);
  std::vector<double> goal(count);
  for (int k = 0; k < count; ++k) {
    g[k] = state->Normalized(k);
    goal[k] = state->Valid(results[k]) ? state->Goal(k, results[k]) : -INFINITY;
  }
  const double loss = options.smoothing_max_loss;
  auto margin = [&](double value) { return loss * std::fabs(value); };
  // Where sample k "should" be: the neighbours' mean; at the ends of an open trajectory, the
  // linear extrapolation of the next two.
  auto target_of = [&](int k) -> Eigen::VectorXd {
    if (plan.periodic) return 0.5 * (g[(k + count - 1) % count] + g[(k + 1) % count]);
    if (k == 0) return 2.0 * g[1] - g[2];
    if (k == count - 1) return 2.0 * g[count - 2] - g[count - 3];
    return 0.5 * (g[k - 1] + g[k + 1]);
  };
  struct Task {
    int k;
    Gains start;
    SynthesisResult result;
  };
  std::vector<Task> tasks;
  std::vector<double> roughness(count);
  for (int k = 0; k < count; ++k) {
    if (plan.Colour(k) != colour) continue;
    const std::vector<int> near = plan.Neighbours(k);
    roughness[k] = RelativeDifference(g[k], target_of(k));
    if (roughness[k] > options.smoothing_threshold) {
      tasks.push_back({k, near.size() == 2 ? Mean(results[near[0]].gains, results[near[1]].gains)
                                           : results[near[0]].gains, {}});
      round.rough.push_back(k);
    }
    int best = -1;
    for (int n : near) {
      if (goal[n] > goal[k] + margin(goal[k]) && (best < 0 || goal[n] > goal[best])) best = n;
    }
    if (best >= 0) {
      tasks.push_back({k, results[best].gains, {}});
      round.better.push_back(k);
    }
  }
  if (tasks.empty()) return false;
  // SynthesizeGains is a function of (sample, start) alone: a start already tried at a sample
  // (an earlier pass, or twice in this colour) is not solved again. Later passes mostly repeat
  // the starts of unchanged neighbours: 44 of the default run's 101 re-solves, bit for bit.
  std::vector<int> source(tasks.size(), -1);  // index into smoothing_trials
  std::vector<int> unsolved;                  // tasks to solve, each with a new trial slot
  std::vector<DesignState::SmoothingTrial>& trials = state->smoothing_trials;
  for (std::size_t j = 0; j < tasks.size(); ++j) {
    for (std::size_t i = 0; i < trials.size() && source[j] < 0; ++i) {
      if (trials[i].k == tasks[j].k && SameGains(trials[i].start, tasks[j].start)) source[j] = static_cast<int>(i);
    }
    if (source[j] >= 0) {
      ++round.reused;
      continue;
    }
    source[j] = static_cast<int>(trials.size());
    trials.push_back({tasks[j].k, tasks[j].start, {}});
    unsolved.push_back(source[j]);
  }
  state->progress.Start("smoothing", static_cast<int>(unsolved.size()));
  round.solves.resize(unsolved.size());
  ParallelFor(static_cast<int>(unsolved.size()), options.threads, [&](int j) {
    DesignState::SmoothingTrial& trial = trials[unsolved[j]];
    // The sample already has valid gains: a re-solve whose reduced-model solution fails is
    // dropped, not continued on the full model (measured at 40 cogiro samples: 4 such re-solves,
    // 30–60× a reduced one, took 80 % of the smoothing's time; the one kept was replaced by the
    // repair later, and the schedule is the same byte for byte without them; on long-span, whose
    // reduced model fails nearly everywhere, the kept ones had moved the gains by ≈ 1e-11). The
    // repair still continues: the schedule may need its result to pass.
    SynthesisOptions synthesis = state->SynthesisAt(trial.k);
    synthesis.full_model_continuation = false;
    trial.result = state->Resolve(trial.k, synthesis, trial.start, &round.solves[j]);
    state->progress.Tick();
  });
  for (std::size_t j = 0; j < tasks.size(); ++j) tasks[j].result = trials[source[j]].result;
  for (Task& task : tasks) {  // in sample order, then mean before neighbour: deterministic
    const int k = task.k;
    const SynthesisResult& candidate = task.result;
    if (!state->Valid(candidate)) continue;
    const double value = state->Goal(k, candidate);
    const double rough =
        RelativeDifference(NormalizedGains(state->Linear(k), candidate.gains), target_of(k));
    const bool better = value > goal[k] + margin(goal[k]);
    const bool smoother = value >= goal[k] - margin(goal[k]) && rough < roughness[k];
    if (std::isfinite(goal[k]) && !better && !smoother) continue;
    const int iterations = results[k].iterations + candidate.iterations;
    results[k] = candidate;
    results[k].iterations = iterations;
    goal[k] = value;
    roughness[k] = rough;
    state->smoothed[k] = true;
    if (round.accepted.empty() || round.accepted.back() != k) round.accepted.push_back(k);
  }
  round.solved = static_cast<int>(unsolved.size());
  round.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  state->design.resolves.push_back(std::move(round));
  return true;
}

}  // namespace

bool SmoothingPass(DesignState* state, int pass) {
  bool any = false;
  for (int colour = 0; colour < 3; ++colour) any = SmoothColour(state, pass, colour) || any;
  return any;
}

}  // namespace cdpm::detail
