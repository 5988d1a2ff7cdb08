// Phase 5b of DesignSchedule (design_phases.h): repair. An interval whose interpolated gains miss
// the criteria at one of its points between samples (closed_loop_criteria.h) gets one of its two
// samples re-solved from the other's gains (so the pair lies on one branch). A new solution is
// kept if it is valid and every interval it affects (PCHIP: the two on each side of the sample)
// then meets the criteria at all its points; of the two, the better goal value. Intervals are
// visited in order, so the result does not depend on the thread count.
// min-vibration: its samples sit on the ζ floor, and re-solving one from its neighbour leaves it
// there, so the dip between them stays. Its re-solve therefore also raises the sample's floor by
// the interval's measured shortfall (repair_margin), a margin that covers the dip it saw.
#include <algorithm>
#include <chrono>
#include <cmath>

#include "cdpm/design/closed_loop_criteria.h"
#include "cdpm/design/parallel_for.h"
#include "design_phases.h"

namespace cdpm::detail {
namespace {

// min-vibration: the repair margin is this multiple of the interval's measured shortfall (the
// dip of the re-solved pair is not exactly the one measured: a little more than it).
constexpr double kRepairMarginFactor = 1.5;

}  // namespace

bool RepairIntervals(DesignState* state, int round_index) {
  const auto start_time = std::chrono::steady_clock::now();
  ScheduleDesign::ResolveRound round;
  round.phase = "repair";
  round.pass = round_index;
  const SamplePlan& plan = state->plan;
  const DesignOptions& options = state->options;
  std::vector<SynthesisResult>& results = state->results;
  const int count = plan.count, num_intervals = plan.num_intervals;
  struct Task {
    int interval, sample, from;
    double margin;  // the sample's repair_margin for this re-solve
    SynthesisResult result;
  };
  const bool vibration = options.synthesis.goal == SynthesisGoal::kMinVibration;
  const double floor = state->Targets().min_ee_damping;
  std::vector<bool> failing(num_intervals, false);
  std::vector<double> shortfall(num_intervals, 0.0);  // floor − the least ζ between samples
  for (const MidpointCheck& mid : state->design.midpoints) {
    if (!PointShortfall(mid.figures, state->Targets(), state->options.synthesis.participation_min).empty()) {
      failing[mid.interval] = true;
      if (mid.figures.num_ee_modes > 0) {
        shortfall[mid.interval] =
            std::max(shortfall[mid.interval], floor - mid.figures.min_ee_damping);
      }
    }
  }
  std::vector<Task> tasks;
  for (int k = 0; k < num_intervals; ++k) {
    if (!failing[k]) continue;
    round.failing.push_back(k);
    const int next = (k + 1) % count;
    auto margin = [&](int sample) {
      return vibration ? state->repair_margin[sample] + kRepairMarginFactor * shortfall[k]
                       : state->repair_margin[sample];
    };
    tasks.push_back({k, next, k, margin(next), {}});
    tasks.push_back({k, k, next, margin(k), {}});
  }
  if (tasks.empty()) return false;
  state->progress.Start("repair", static_cast<int>(tasks.size()));
  round.solves.resize(tasks.size());
  ParallelFor(static_cast<int>(tasks.size()), options.threads, [&](int j) {
    SynthesisOptions synthesis = state->SynthesisAt(tasks[j].sample);
    synthesis.damping_target = std::min(
        1.0, synthesis.damping_target + tasks[j].margin - state->repair_margin[tasks[j].sample]);
    tasks[j].result =
        state->Resolve(tasks[j].sample, synthesis, results[tasks[j].from].gains, &round.solves[j]);
    state->progress.Tick();
  });
  bool changed = false;
  for (std::size_t j = 0; j + 1 < tasks.size(); j += 2) {
    int chosen = -1;
    double chosen_value = -INFINITY;
    for (std::size_t c = j; c < j + 2; ++c) {
      const Task& task = tasks[c];
      if (!state->Valid(task.result)) continue;
      SynthesisResult saved = results[task.sample];
      results[task.sample] = task.result;
      const GainSchedule trial = GainSchedule::FromData(BuildScheduleData(*state));
      results[task.sample] = std::move(saved);
      bool passes = true;
      for (int d = -2; d <= 1 && passes; ++d) {
        const int m = plan.periodic ? (task.sample + d + count) % count : task.sample + d;
        if (m >= 0 && m < num_intervals) passes = IntervalPasses(*state, trial, m);
      }
      const double value = state->Goal(task.sample, task.result);
      if (passes && value > chosen_value) {
        chosen = static_cast<int>(c);
        chosen_value = value;
      }
    }
    if (chosen < 0) continue;
    Task& task = tasks[chosen];
    task.result.iterations += results[task.sample].iterations;
    results[task.sample] = std::move(task.result);
    state->repair_margin[task.sample] = task.margin;
    state->smoothed[task.sample] = true;
    round.accepted.push_back(task.sample);
    changed = true;
  }
  round.solved = static_cast<int>(tasks.size());
  round.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  state->design.resolves.push_back(std::move(round));
  return changed;
}

}  // namespace cdpm::detail
