// The paper case's whole schedule synthesis (40 samples, rate, defaults; target
// < 10 s wall on 2 cores) and the plain baseline, with the damping they reach as counters:
//   min_zeta / max_zeta: range over the samples of the min EE damping ratio,
//   min_sigma: smallest min EE decay rate [1/s], mid_min_zeta: min EE damping between samples
//   (interpolated gains), process_cpu_s: CPU time of all threads (std::clock) [s].
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <ctime>

#include "cdpm/design/schedule_synthesis.h"

namespace cdpm {
namespace {

void Report(benchmark::State& state, const ScheduleDesign& d) {
  double z_min = INFINITY, z_max = -INFINITY, s_min = INFINITY, mid_z = INFINITY;
  for (const SampleDesign& s : d.samples) {
    z_min = std::min(z_min, s.figures.min_ee_damping);
    z_max = std::max(z_max, s.figures.min_ee_damping);
    s_min = std::min(s_min, s.figures.min_ee_decay);
  }
  for (const MidpointCheck& m : d.midpoints) mid_z = std::min(mid_z, m.figures.min_ee_damping);
  state.counters["min_zeta"] = z_min;
  state.counters["max_zeta"] = z_max;
  state.counters["min_sigma"] = s_min;
  state.counters["mid_min_zeta"] = mid_z;
  state.counters["failures"] = static_cast<double>(d.failures.size());
  state.counters["synthesis_s"] = d.wall_time_s.synthesis + d.wall_time_s.smoothing;
}

void RunDesign(benchmark::State& state, bool baseline) {
  DesignOptions options;  // the paper case's defaults: 40 samples, sag IK, rate, max-damping
  options.threads = static_cast<int>(state.range(0));
  options.baseline = baseline;
  ScheduleDesign design;
  const std::clock_t cpu_start = std::clock();
  for (auto _ : state) {
    design = DesignSchedule(PaperRobot(), PaperCircle(), options);
    benchmark::DoNotOptimize(design.samples.data());
  }
  state.counters["process_cpu_s"] =
      static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC / state.iterations();
  Report(state, design);
}

void BM_PaperCaseSynthesis(benchmark::State& state) { RunDesign(state, false); }
void BM_PaperCaseBaseline(benchmark::State& state) { RunDesign(state, true); }

BENCHMARK(BM_PaperCaseSynthesis)->Arg(1)->Arg(2)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);
BENCHMARK(BM_PaperCaseBaseline)->Arg(1)->Arg(2)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond);

}  // namespace
}  // namespace cdpm

BENCHMARK_MAIN();
