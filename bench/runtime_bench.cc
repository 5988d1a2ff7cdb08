// The runtime's hot path and its loader (targets on this machine: evaluate + controller
// step for N = 4 with 64 samples < 100 ns per call; loading a 1000-sample schedule < 50 ms).
#include <benchmark/benchmark.h>

#include <cstdio>
#include <string>

#include "cdpm/runtime/gain_schedule.h"
#include "cdpm/runtime/schedule_interpolator.h"
#include "cdpm/runtime/vibration_controller.h"
#include "json/json_field.h"

namespace cdpm {
namespace {

const std::string kExample = std::string(CDPM_SOURCE_DIR) + "/examples/schedules/example-rate.json";

// The example (N = 4, 64 samples, periodic) with the interpolation asked for: the gains' method
// (the nominal configuration follows it) or, for kSpline, what the designer writes (PCHIP gains,
// spline nominal configuration).
GainSchedule Example(Interpolation interpolation) {
  ScheduleData data = LoadGainSchedule(kExample).data();
  data.interpolation = interpolation == Interpolation::kSpline ? Interpolation::kPchip : interpolation;
  data.nominal_interpolation = interpolation;
  return GainSchedule::FromData(data);
}

// One control period at 1 kHz along the schedule: s advances 1 ms per call (wrapping).
void BM_ControllerStep(benchmark::State& state) {
  VibrationController controller(Example(static_cast<Interpolation>(state.range(0))));
  const Eigen::Vector4d tensions = controller.schedule().data().samples[0].tensions_ref +
                                   Eigen::Vector4d(1.0, -2.0, 0.5, 3.0);
  const Eigen::Vector4d offsets(0.001, -0.002, 0.0, 0.003);
  Eigen::Vector4d command;
  double s = 0.0;
  for (auto _ : state) {
    controller.Step(s, tensions, offsets, command);
    benchmark::DoNotOptimize(command.data());
    s += 1e-3;
  }
  const auto interpolation = static_cast<Interpolation>(state.range(0));
  state.SetLabel(interpolation == Interpolation::kSpline ? "pchip gains, spline nominal (designer's)"
                                                         : InterpolationName(interpolation));
}
BENCHMARK(BM_ControllerStep)->Arg(static_cast<int>(Interpolation::kLinear))
                            ->Arg(static_cast<int>(Interpolation::kPchip))
                            ->Arg(static_cast<int>(Interpolation::kSpline));

// Random access (the interval hint misses): s jumps around the period.
void BM_EvaluateRandomS(benchmark::State& state) {
  const GainSchedule schedule = Example(Interpolation::kPchip);
  ScheduleWorkspace workspace(schedule);
  ScheduleEvaluation out(schedule);
  unsigned k = 0;
  for (auto _ : state) {
    k = k * 1664525u + 1013904223u;
    Evaluate(schedule, 10.0 * (k >> 8) / 16777216.0, &workspace, &out);
    benchmark::DoNotOptimize(out.K_T.data());
  }
}
BENCHMARK(BM_EvaluateRandomS);

// The text of a 1000-sample schedule: the example resampled (N = 4, rate, PCHIP).
std::string Schedule1000Text() {
  const GainSchedule example = Example(Interpolation::kPchip);
  ScheduleWorkspace workspace(example);
  ScheduleEvaluation e(example);
  ScheduleData data = example.data();
  data.samples.clear();
  for (int k = 0; k < 1000; ++k) {
    ScheduleSample x;
    x.s = 10.0 * k / 1000;
    Evaluate(example, x.s, &workspace, &e);
    x.K_T = e.K_T;
    x.K_L = e.K_L;
    x.lengths = e.lengths;
    x.tensions_ref = e.tensions_ref;
    x.ee_position = e.ee_position;
    data.samples.push_back(x);
  }
  return GainScheduleToJson(GainSchedule::FromData(data));
}

void BM_Parse1000Samples(benchmark::State& state) {
  const std::string text = Schedule1000Text();
  for (auto _ : state) {
    GainSchedule schedule = ParseGainSchedule(text);
    benchmark::DoNotOptimize(&schedule);
  }
  state.SetLabel(std::to_string(text.size() / 1024) + " KiB");
}
BENCHMARK(BM_Parse1000Samples)->Unit(benchmark::kMillisecond);

// What bounds the load: nlohmann's DOM of the same text, with the reader's duplicate-key check
// (detail::ParseJsonText) and without (nlohmann::json::parse); the rest of BM_Parse1000Samples is
// the conversion to ScheduleData and GainSchedule::FromData.
void BM_Parse1000SamplesJsonOnly(benchmark::State& state) {
  const std::string text = Schedule1000Text();
  const bool checked = state.range(0) != 0;
  for (auto _ : state) {
    nlohmann::json document = checked ? detail::ParseJsonText(text, "schedule") : nlohmann::json::parse(text);
    benchmark::DoNotOptimize(&document);
  }
  state.SetLabel(checked ? "detail::ParseJsonText (duplicate-key check)" : "nlohmann::json::parse");
}
BENCHMARK(BM_Parse1000SamplesJsonOnly)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);

void BM_Load1000SampleFile(benchmark::State& state) {
  const std::string path = "/tmp/cdpm_runtime_bench_1000.json";
  SaveGainSchedule(GainSchedule::FromData(ParseGainSchedule(Schedule1000Text()).data()), path);
  for (auto _ : state) {
    GainSchedule schedule = LoadGainSchedule(path);
    benchmark::DoNotOptimize(&schedule);
  }
  std::remove(path.c_str());
}
BENCHMARK(BM_Load1000SampleFile)->Unit(benchmark::kMillisecond);

void BM_Write1000Samples(benchmark::State& state) {
  const GainSchedule schedule = ParseGainSchedule(Schedule1000Text());
  for (auto _ : state) {
    std::string text = GainScheduleToJson(schedule);
    benchmark::DoNotOptimize(text.data());
  }
}
BENCHMARK(BM_Write1000Samples)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace cdpm

BENCHMARK_MAIN();
