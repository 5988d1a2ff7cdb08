// The simulation's step loop does not allocate (docs/simulate-command.md, Performance): a run
// twice as long allocates no more, except Eigen's one index array per Jacobian factorisation.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <new>

#include "cdpm/design/paper_controller.h"
#include "cdpm/design/simulation.h"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t size) {
  ++g_allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace cdpm {
namespace {

struct Count {
  long allocations;
  long factorizations;
};

Count CountedRun(const FeModel& model, const GainSchedule& schedule, double duration) {
  SimulationOptions options;
  options.duration = duration;
  options.output_interval = duration;  // the series is preallocated anyway; keep it small
  const long before = g_allocations.load();
  const SimulationResult r =
      Simulate(model, PaperCircle(), {ControllerKind::kSchedule, &schedule}, options);
  EXPECT_EQ(r.status, SimulationStatus::kCompleted) << r.message;
  return {g_allocations.load() - before, r.summary.factorizations};
}

TEST(SimulationAllocations, StepLoopAllocatesOnlyPerFactorization) {
  const FeModel model(PaperRobot());
  const int n = model.num_cables();
  const GainSchedule schedule = ConstantGainSchedule(
      PaperRobot(), PaperCircle(), IkMethod::kSag, ActuatorKind::kRate, 0.0,
      -3e-3 * Eigen::MatrixXd::Identity(n, n), Eigen::VectorXd::Ones(n), 10);
  const Count short_run = CountedRun(model, schedule, 0.5);
  const Count long_run = CountedRun(model, schedule, 1.0);  // 500 more steps
  std::printf("allocations %ld vs %ld, factorisations %ld vs %ld\n", short_run.allocations,
              long_run.allocations, short_run.factorizations, long_run.factorizations);
  EXPECT_GT(long_run.factorizations, 0);
  EXPECT_LE(long_run.allocations - short_run.allocations,
            long_run.factorizations - short_run.factorizations);
}

}  // namespace
}  // namespace cdpm
