// One sample's gain synthesis at the paper case's circle centre (rate actuator, β = 1e-5 s,
// n = 5: 51 dofs, 106 closed-loop states): cold (start from the decentralised scan) and warm
// (start from the solution at the neighbouring circle sample, 2π/40 away), for both backends;
// the independent AnalyzeClosedLoop; and the baseline 1-D scan. Counters report the figures
// from the full-model check.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "cdpm/design/gain_synthesis.h"
#include "cdpm/design/inverse_kinematics.h"
#include "cdpm/design/linearization.h"

namespace cdpm {
namespace {

LinearModel PaperModelAt(const Eigen::Vector3d& p) {
  RobotDescription robot = PaperRobot();
  robot.rayleigh_beta = 1e-5;  // the design assumption when the robot's Rayleigh is zero
  const FeModel fe(robot);
  return Linearize(fe, SolveInverseKinematics(fe, p, Eigen::Vector3d::Zero(), IkMethod::kSag));
}

const LinearModel& Centre() {
  static const LinearModel model = PaperModelAt(Eigen::Vector3d::Zero());
  return model;
}

// The circle's sample next to the centre's x-axis point is used as the warm start's source.
const LinearModel& CircleSample(int k) {
  static const LinearModel first = PaperModelAt({1.0, 0.0, 0.0});
  static const LinearModel second =
      PaperModelAt({std::cos(2 * M_PI / 40), std::sin(2 * M_PI / 40), 0.0});
  return k == 0 ? first : second;
}

void Report(benchmark::State& state, const SynthesisResult& r) {
  state.counters["min_ee_damping"] = r.figures.min_ee_damping;
  state.counters["min_ee_decay"] = r.figures.min_ee_decay;
  state.counters["abscissa"] = r.figures.spectral_abscissa;
  state.counters["evaluations"] = r.evaluations;
  state.counters["converged"] = r.status == SynthesisStatus::kConverged;
}

SynthesisOptions Options(int solver) {
  SynthesisOptions options;
  options.solver = solver == 0 ? SolverBackend::kNlopt : SolverBackend::kIpopt;
  return options;
}

void BM_SynthesizeCold(benchmark::State& state) {
  const SynthesisOptions options = Options(state.range(0));
  SynthesisResult result;
  for (auto _ : state) {
    result = SynthesizeGains(Centre(), ActuatorModel{}, options);
    benchmark::DoNotOptimize(result);
  }
  Report(state, result);
}
BENCHMARK(BM_SynthesizeCold)->Arg(0)->Arg(1)->ArgName("ipopt")->Unit(benchmark::kMillisecond);

void BM_SynthesizeWarm(benchmark::State& state) {
  const SynthesisOptions options = Options(state.range(0));
  const SynthesisResult neighbour = SynthesizeGains(CircleSample(0), ActuatorModel{}, options);
  SynthesisResult result;
  for (auto _ : state) {
    result = SynthesizeGains(CircleSample(1), ActuatorModel{}, options, &neighbour.gains);
    benchmark::DoNotOptimize(result);
  }
  Report(state, result);
  state.counters["gain_change"] = (result.gains.K_T - neighbour.gains.K_T).norm() /
                                  neighbour.gains.K_T.norm();
}
BENCHMARK(BM_SynthesizeWarm)->Arg(0)->Arg(1)->ArgName("ipopt")->Unit(benchmark::kMillisecond);

void BM_AnalyzeClosedLoop(benchmark::State& state) {
  const SynthesisResult solved = SynthesizeGains(Centre(), ActuatorModel{}, SynthesisOptions{});
  for (auto _ : state) {
    benchmark::DoNotOptimize(AnalyzeClosedLoop(Centre(), ActuatorModel{}, solved.gains));
  }
}
BENCHMARK(BM_AnalyzeClosedLoop)->Unit(benchmark::kMillisecond);

void BM_BaselineScan(benchmark::State& state) {
  SynthesisResult result;
  for (auto _ : state) {
    result = ScanDecentralizedGain(Centre(), ActuatorModel{}, SynthesisOptions{}, 1.0);
    benchmark::DoNotOptimize(result);
  }
  Report(state, result);
}
BENCHMARK(BM_BaselineScan)->Unit(benchmark::kMillisecond);

// The 40 circle samples chained one after the other on one thread (each warm-started from the
// previous sample's gains, no smoothing): the synthesis part of the paper-case schedule. The
// linear models are built outside the timed loop.
void BM_CircleChain(benchmark::State& state) {
  std::vector<LinearModel> models;
  for (int k = 0; k < 40; ++k) {
    const double a = 2 * M_PI * k / 40;
    models.push_back(PaperModelAt({std::cos(a), std::sin(a), 0.0}));
  }
  const SynthesisOptions options = Options(state.range(0));
  double min_damping = 1, min_decay = INFINITY, abscissa = -INFINITY, max_change = 0;
  int converged = 0, jumps = 0;
  for (auto _ : state) {
    Gains previous;
    for (int k = 0; k < 40; ++k) {
      const SynthesisResult r =
          SynthesizeGains(models[k], ActuatorModel{}, options, k > 0 ? &previous : nullptr);
      converged += r.status == SynthesisStatus::kConverged;
      min_damping = std::min(min_damping, r.figures.min_ee_damping);
      min_decay = std::min(min_decay, r.figures.min_ee_decay);
      abscissa = std::max(abscissa, r.figures.spectral_abscissa);
      if (k > 0) {
        const double change = (r.gains.K_T - previous.K_T).norm() / previous.K_T.norm();
        max_change = std::max(max_change, change);
        jumps += change > 0.05;
      }
      previous = r.gains;
    }
  }
  state.counters["converged"] = converged;
  state.counters["min_ee_damping"] = min_damping;
  state.counters["min_ee_decay"] = min_decay;
  state.counters["abscissa"] = abscissa;
  state.counters["max_gain_change"] = max_change;
  state.counters["jumps_over_5pct"] = jumps;
}
// NLopt only by default: the Ipopt chain takes ~74 s CPU (--benchmark_filter plus Arg 1 by
// editing, figures in docs/synthesis.md).
BENCHMARK(BM_CircleChain)->Arg(0)->ArgName("ipopt")->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace
}  // namespace cdpm

BENCHMARK_MAIN();
