// The nonlinear simulation: 10 s of the paper case (circle, from rest) with the
// scheduled controller (target < 1 s wall), and how the cost grows with the elements per cable
// n = 5, 10, 20, 40. Counters: rtf = simulated / wall time of the integration loop, newton =
// Newton iterations per step, factor = Jacobian factorisations per step, setup_s = IK table,
// initial equilibrium, pattern analysis (not in the loop).
//
// The schedule: schedules/paper-circle-max-damping.json (`make schedules`; the README's figures
// were measured with it) when present; otherwise a
// fixed-gain rate schedule along the circle with the decentralised-scan gains at its centre
// (same cost structure: interpolation, controller, winch state), stated on stderr.
//
// BM_CogiroPlatformNoControl: the rigid-platform robot examples/robots/cogiro.json (8 cables,
// n = 10, 222 dofs) along the first 10 s of examples/trajectories/cogiro-tour.json (position and
// orientation), no control, from rest (issue 14: target >= 20x real time). cpu_rtf = 10 s / the
// CPU time of the whole Simulate call (setup included: the sag IK table of 500 poses),
// loop_cpu_rtf = 10 s / the integration loop's CPU time.
#include <benchmark/benchmark.h>

#include <time.h>

#include <cstdio>
#include <fstream>
#include <memory>

#include "cdpm/design/gain_synthesis.h"
#include "cdpm/design/inverse_kinematics.h"
#include "cdpm/design/linearization.h"
#include "cdpm/design/schedule_synthesis.h"
#include "cdpm/design/paper_controller.h"
#include "cdpm/design/platform_model.h"
#include "cdpm/design/simulation.h"

namespace cdpm {
namespace {

const GainSchedule& PaperSchedule() {
  static const std::unique_ptr<GainSchedule> schedule = [] {
    const std::string path = std::string(CDPM_SOURCE_DIR) + "/schedules/paper-circle-max-damping.json";
    if (std::ifstream(path).good()) {
      std::fprintf(stderr, "simulation_bench: schedule %s\n", path.c_str());
      return std::make_unique<GainSchedule>(LoadGainSchedule(path));
    }
    RobotDescription robot = PaperRobot();
    robot.rayleigh_beta = kAssumedStructuralBeta;
    const FeModel model(robot);
    const Equilibrium eq =
        SolveInverseKinematics(model, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), IkMethod::kSag);
    const ActuatorModel actuator;  // rate, no lag
    const Gains gains = ScanDecentralizedGain(Linearize(model, eq), actuator, SynthesisOptions{}, 1.0).gains;
    std::fprintf(stderr, "simulation_bench: %s not found; fixed-gain rate schedule K_T = %.3g I, K_L = 1\n",
                 path.c_str(), gains.K_T(0, 0));
    return std::make_unique<GainSchedule>(ConstantGainSchedule(
        PaperRobot(), PaperCircle(), IkMethod::kSag, ActuatorKind::kRate, 0.0, gains.K_T, gains.K_L));
  }();
  return *schedule;
}

double ProcessCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

// Runs `simulate` every iteration and sets the counters of the file comment.
template <typename Simulation>
void Measure(benchmark::State& state, int dofs, Simulation simulate) {
  SimulationResult result;
  double loop_s = 0.0, cpu_s = 0.0;
  for (auto _ : state) {
    const double cpu0 = ProcessCpuSeconds();
    result = simulate();
    cpu_s += ProcessCpuSeconds() - cpu0;
    loop_s += result.summary.wall_time_s;
    benchmark::DoNotOptimize(result.summary.ee_error_max_mm.data());
  }
  const SimulationSummary& s = result.summary;
  state.counters["rtf"] = s.duration_s * state.iterations() / loop_s;
  state.counters["cpu_rtf"] = s.duration_s * state.iterations() / cpu_s;
  state.counters["loop_cpu_rtf"] = s.duration_s / s.loop_cpu_time_s;  // the last run's loop
  state.counters["loop_s"] = loop_s / state.iterations();
  state.counters["setup_s"] = s.setup_time_s;
  state.counters["newton"] = static_cast<double>(s.newton_iterations) / s.steps;
  state.counters["factor"] = static_cast<double>(s.factorizations) / s.steps;
  state.counters["dofs"] = dofs;
  state.counters["ok"] = s.status == SimulationStatus::kCompleted;
}

void Run(benchmark::State& state, ControllerKind kind) {
  RobotDescription robot = kind == ControllerKind::kSchedule ? PaperSchedule().data().robot : PaperRobot();
  robot.elements_per_cable = static_cast<int>(state.range(0));
  const FeModel model(robot);
  SimulationController controller;
  controller.kind = kind;
  if (kind == ControllerKind::kSchedule) controller.schedule = &PaperSchedule();
  SimulationOptions options;  // 10 s, 1 kHz, generalised-α, from rest
  Measure(state, model.num_dofs(), [&] { return Simulate(model, PaperCircle(), controller, options); });
}

void BM_CogiroPlatformNoControl(benchmark::State& state) {
  RobotDescription robot = LoadRobotFile(std::string(CDPM_SOURCE_DIR) + "/examples/robots/cogiro.json");
  robot.elements_per_cable = static_cast<int>(state.range(0));
  const PlatformModel model(robot);
  const Trajectory tour = LoadTrajectoryFile(std::string(CDPM_SOURCE_DIR) + "/examples/trajectories/cogiro-tour.json");
  SimulationOptions options;
  options.duration = 10.0;
  options.record_series = false;
  Measure(state, model.num_dofs(), [&] { return Simulate(model, tour, SimulationController{}, options); });
}

void BM_PaperCircleScheduled(benchmark::State& state) { Run(state, ControllerKind::kSchedule); }
void BM_PaperCircleNoControl(benchmark::State& state) { Run(state, ControllerKind::kNone); }

BENCHMARK(BM_PaperCircleScheduled)->Arg(5)->Arg(10)->Arg(20)->Arg(40)->Iterations(1)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PaperCircleNoControl)->Arg(5)->Arg(10)->Arg(20)->Arg(40)->Iterations(1)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CogiroPlatformNoControl)->Arg(10)->Iterations(1)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace cdpm

BENCHMARK_MAIN();
