// The runtime's hot path and its loader (targets on this machine: evaluate + controller
// step for N = 4 with 64 samples < 100 ns per call; loading a 1000-sample schedule < 50 ms).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "cdpm/runtime/gain_schedule.h"
#include "cdpm/runtime/schedule_interpolator.h"
#include "cdpm/runtime/vibration_controller.h"
#include "cdpm/runtime/workspace_schedule.h"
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
// The DOM of `text`: with the reader's duplicate-key check (range(0) = 1) or nlohmann's plain parse.
void ParseDom(benchmark::State& state, const std::string& text) {
  const bool checked = state.range(0) != 0;
  for (auto _ : state) {
    nlohmann::json document = checked ? detail::ParseJsonText(text, "bench") : nlohmann::json::parse(text);
    benchmark::DoNotOptimize(&document);
  }
  state.SetLabel(checked ? "detail::ParseJsonText (duplicate-key check)" : "nlohmann::json::parse");
}

void BM_Parse1000SamplesJsonOnly(benchmark::State& state) { ParseDom(state, Schedule1000Text()); }
BENCHMARK(BM_Parse1000SamplesJsonOnly)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);

// An array of 32 000 waypoint-like objects: nlohmann's parse with a callback rescans the array
// after every object (quadratic, ~40x the plain parse at this size); detail::ParseJsonText builds
// the DOM from SAX events and must stay near the plain parse.
void BM_ParseArrayOfObjects(benchmark::State& state) {
  std::string text = "[";
  for (int k = 0; k < 32000; ++k) text += (k > 0 ? ", {\"t\": " : "{\"t\": ") + std::to_string(k) + ", \"p\": [0.5, 0.25, -1]}";
  text += "]";
  ParseDom(state, text);
}
BENCHMARK(BM_ParseArrayOfObjects)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);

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

// ---- The position-scheduled step (docs/model.md §10; target: <= 150 ns for N = 4) ----
namespace cdpm {
namespace {

// A workspace schedule for N cables on an 11 × 9 × 5 grid over [−5, 5] × [−4, 4] × [−3, 1] m
// (1 m spacing), cubic L₀. Node values are smooth made-up numbers: the cost does not depend on
// them. N = 8: the paper box with 4 more anchors at the middles of its long and short sides.
// anchor: with the anchor-tension sensor's blocks (K_A, anchor_tensions_ref, anchor_tensions_acc).
WorkspaceSchedule BenchWorkspace(int n, bool anchor = false) {
  WorkspaceScheduleData data;
  data.sensors.anchor_tension = anchor;
  data.robot = PaperRobot();
  if (n == 8) {
    for (const Eigen::Vector3d& a : {Eigen::Vector3d(0, 15, 10), Eigen::Vector3d(-20, 0, 10),
                                     Eigen::Vector3d(0, -15, 10), Eigen::Vector3d(20, 0, 10)}) {
      data.robot.anchors.push_back(a);
      data.robot.cables.push_back(data.robot.cables[0]);
    }
  }
  data.axes = {{{-5, -4, -3, -2, -1, 0, 1, 2, 3, 4, 5}, {-4, -3, -2, -1, 0, 1, 2, 3, 4}, {-3, -2, -1, 0, 1}}};
  for (const double z : data.axes[2]) {
    for (const double y : data.axes[1]) {
      for (const double x : data.axes[0]) {
        WorkspaceNode node;
        node.feasible = true;
        node.ee_position = Eigen::Vector3d(x, y, z);
        const double w = 1.0 + 0.01 * x - 0.02 * y + 0.015 * z;
        node.lengths = Eigen::VectorXd::Constant(n, 27.0 * w);
        node.tensions_ref = Eigen::VectorXd::Constant(n, 60.0 * w);
        node.lengths_acc = Eigen::MatrixXd::Constant(n, 3, 1e-4 * w);
        node.tensions_acc = Eigen::MatrixXd::Constant(n, 3, 5.0 * w);
        node.K_T = -1e-4 * w * Eigen::MatrixXd::Identity(n, n) + Eigen::MatrixXd::Constant(n, n, 1e-6);
        node.K_L = Eigen::VectorXd::Constant(n, 0.5 * w);
        if (anchor) {
          node.K_A = -5e-5 * w * Eigen::MatrixXd::Identity(n, n) + Eigen::MatrixXd::Constant(n, n, 5e-7);
          node.anchor_tensions_ref = Eigen::VectorXd::Constant(n, 62.0 * w);
          node.anchor_tensions_acc = Eigen::MatrixXd::Constant(n, 3, 5.2 * w);
        }
        data.nodes.push_back(node);
      }
    }
  }
  return WorkspaceSchedule::FromData(data);
}

// One control period at 1 kHz along a circle of radius 1 m through the grid (p_cmd, a_cmd move):
// step(p, a, tensions, offsets, command) per iteration.
template <typename StepFn>
void StepAlongCircle(benchmark::State& state, int n, const StepFn& step) {
  const Eigen::VectorXd tensions = Eigen::VectorXd::LinSpaced(n, 55.0, 65.0);
  const Eigen::VectorXd offsets = Eigen::VectorXd::LinSpaced(n, -0.002, 0.002);
  Eigen::VectorXd command(n);
  double t = 0.0;
  const double omega = 2 * 3.14159265358979323846 / 10.0;
  for (auto _ : state) {
    const Eigen::Vector3d p(0.3 + std::cos(omega * t), 0.2 + std::sin(omega * t), -0.4);
    const Eigen::Vector3d a = -omega * omega * Eigen::Vector3d(std::cos(omega * t), std::sin(omega * t), 0.0);
    step(p, a, tensions, offsets, command);
    benchmark::DoNotOptimize(command.data());
    t += 1e-3;
  }
}

void BM_WorkspaceControllerStep(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  WorkspaceVibrationController controller(BenchWorkspace(n));
  StepAlongCircle(state, n, [&](const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::VectorXd& tensions,
                                const Eigen::VectorXd& offsets, Eigen::VectorXd& command) {
    controller.Step(p, a, tensions, offsets, command);
  });
  state.SetLabel("N = " + std::to_string(n) + ", gains + T_ref (trilinear)");
}
BENCHMARK(BM_WorkspaceControllerStep)->Arg(4)->Arg(8);

// The extended step of an anchor-tension schedule: K_A and T_A,ref = T_A0 + (∂T_A/∂a) a too.
void BM_WorkspaceStepAnchorTension(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  WorkspaceVibrationController controller(BenchWorkspace(n, true));
  const Eigen::VectorXd anchor_tensions = Eigen::VectorXd::LinSpaced(n, 57.0, 67.0);
  StepAlongCircle(state, n, [&](const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::VectorXd& tensions,
                                const Eigen::VectorXd& offsets, Eigen::VectorXd& command) {
    controller.Step(p, a, tensions, anchor_tensions, offsets, command);
  });
  state.SetLabel("N = " + std::to_string(n) + ", + K_A, T_A,ref (anchor tension)");
}
BENCHMARK(BM_WorkspaceStepAnchorTension)->Arg(4)->Arg(8);

// The step plus L_nom (cubic L₀): what a controller that also commands the winches needs.
void BM_WorkspaceStepWithNominalLengths(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  WorkspaceVibrationController controller(BenchWorkspace(n));
  const Eigen::VectorXd tensions = Eigen::VectorXd::LinSpaced(n, 55.0, 65.0);
  const Eigen::VectorXd offsets = Eigen::VectorXd::LinSpaced(n, -0.002, 0.002);
  Eigen::VectorXd command(n);
  double t = 0.0;
  for (auto _ : state) {
    const Eigen::Vector3d p(0.3 + std::cos(0.6 * t), 0.2 + std::sin(0.6 * t), -0.4);
    controller.Step(p, Eigen::Vector3d(0.1, 0.0, 0.0), tensions, offsets, command);
    benchmark::DoNotOptimize(controller.last_evaluation().lengths.data());
    t += 1e-3;
  }
  state.SetLabel("N = " + std::to_string(n) + ", + L_nom (cubic L0)");
}
BENCHMARK(BM_WorkspaceStepWithNominalLengths)->Arg(4)->Arg(8);

}  // namespace
}  // namespace cdpm

BENCHMARK_MAIN();
