// The rigid platform's schedule synthesis (issue 14 §7: a 40-sample cogiro schedule under 30 s
// wall on 2 cores): examples/robots/cogiro.json along examples/trajectories/cogiro-tour.json with
// the stored schedule's floor (--damping-target 0.5, max-damping), K = range(0) samples on
// range(1) threads, so that the cost per sample can be read against K. Counters:
//   process_cpu_s: CPU time of all threads (std::clock) [s]; cpu_per_sample_s: the same over K;
//   min_zeta / mid_min_zeta: the least min EE damping at the samples / between them;
//   nominal_s, synthesis_s, smoothing_s, validation_s: the phases' wall times [s];
//   smoothing_solves, repair_solves: the re-solves of those phases (ScheduleDesign::resolves),
//   full_model_solves: those continued on the full model (smoothing: none, it drops them).
// One run of K = 40 costs ≈ 80 s CPU under load: `build/bench/platform_synthesis_bench
// --benchmark_filter='Cogiro/40'` (README, "Synthesis").
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <string>

#include "cdpm/runtime/robot_description.h"
#include "cdpm/design/schedule_synthesis.h"
#include "cdpm/design/trajectory.h"

namespace cdpm {
namespace {

void BM_CogiroSynthesis(benchmark::State& state) {
  const std::string root = CDPM_SOURCE_DIR;
  const RobotDescription robot = LoadRobotFile(root + "/examples/robots/cogiro.json");
  const Trajectory tour = LoadTrajectoryFile(root + "/examples/trajectories/cogiro-tour.json");
  DesignOptions options;  // sag IK, rate, max-damping: the Makefile's cogiro line
  options.samples = static_cast<int>(state.range(0));
  options.threads = static_cast<int>(state.range(1));
  options.synthesis.damping_target = 0.5;
  ScheduleDesign design;
  const std::clock_t cpu_start = std::clock();
  for (auto _ : state) {
    design = DesignSchedule(robot, tour, options);
    benchmark::DoNotOptimize(design.samples.data());
  }
  const double cpu = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC / state.iterations();
  double z_min = INFINITY, mid_z = INFINITY;
  for (const SampleDesign& s : design.samples) z_min = std::min(z_min, s.figures.min_ee_damping);
  for (const MidpointCheck& m : design.midpoints) mid_z = std::min(mid_z, m.figures.min_ee_damping);
  state.counters["process_cpu_s"] = cpu;
  state.counters["cpu_per_sample_s"] = cpu / options.samples;
  state.counters["min_zeta"] = z_min;
  state.counters["mid_min_zeta"] = mid_z;
  state.counters["failures"] = static_cast<double>(design.failures.size());
  state.counters["nominal_s"] = design.wall_time_s.nominal;
  state.counters["synthesis_s"] = design.wall_time_s.synthesis;
  state.counters["smoothing_s"] = design.wall_time_s.smoothing;
  state.counters["validation_s"] = design.wall_time_s.validation;
  int smoothing = 0, repair = 0, full = 0;
  for (const ScheduleDesign::ResolveRound& r : design.resolves) {
    (std::string(r.phase) == "smoothing" ? smoothing : repair) += r.solved;
    for (const ScheduleDesign::ResolveRound::Solve& solve : r.solves) full += solve.full_model;
  }
  state.counters["smoothing_solves"] = smoothing;
  state.counters["repair_solves"] = repair;
  state.counters["full_model_solves"] = full;
}

BENCHMARK(BM_CogiroSynthesis)
    ->Args({5, 2})
    ->Args({10, 2})
    ->Args({20, 2})
    ->Args({40, 2})
    ->Iterations(1)
    ->UseRealTime()
    ->Unit(benchmark::kSecond);

}  // namespace
}  // namespace cdpm

BENCHMARK_MAIN();
