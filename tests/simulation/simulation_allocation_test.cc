// The simulation's step loop does not allocate (docs/simulate-command.md, Performance): a run
// twice as long allocates no more, except Eigen's one index array per Jacobian factorisation.
// Counted with the shared guard of tests/support: operator new and (glibc, no sanitizer) malloc,
// where Eigen's dense storage comes from.
#include <gtest/gtest.h>

#include <cstdio>

#include "cdpm/design/paper_controller.h"
#include "cdpm/design/simulation.h"
#include "support/allocation_guard.h"

namespace cdpm {
namespace {

using testing::AllocationGuard;

// The guard must see what the step loop could allocate: a dynamic Eigen temporary.
TEST(SimulationAllocations, TheGuardSeesAnEigenTemporary) {
  if (!testing::AllocationGuardCountsMalloc()) {
    GTEST_SKIP() << "sanitizer build: malloc belongs to the sanitizer, only operator new is counted";
  }
  volatile int size = 40;  // not a compile-time constant: the allocation cannot be elided
  const Eigen::VectorXd a = Eigen::VectorXd::LinSpaced(size, 0.0, 1.0);
  long count = 0;
  double norm = 0.0;
  {
    AllocationGuard guard;
    const Eigen::VectorXd temporary = 2.0 * a + a.cwiseAbs2();
    norm = temporary.norm();
    count = guard.count();
  }
  EXPECT_GT(count, 0);
  EXPECT_GT(norm, 0.0);
}

struct Count {
  long allocations;
  long factorizations;
};

Count CountedRun(const FeModel& model, const GainSchedule& schedule, double duration,
                 const std::vector<Disturbance>& disturbances = {}) {
  SimulationOptions options;
  options.duration = duration;
  options.disturbances = disturbances;
  options.twin_threads = 1;  // the same allocations whatever the scheduling of threads
  options.output_interval = duration;  // the series is preallocated anyway; keep it small
  long allocations = 0;
  SimulationResult r;
  {
    AllocationGuard guard;
    r = Simulate(model, PaperCircle(), {ControllerKind::kSchedule, &schedule}, options);
    allocations = guard.count();
  }
  EXPECT_EQ(r.status, SimulationStatus::kCompleted) << r.message;
  return {allocations, r.summary.factorizations + r.summary.twin_factorizations};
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

// With disturbances (every kind) the two runs' loops stay allocation-free: the gust series, the
// EE tracks and the caused series are sized before the loops (one allocation each, whatever the
// duration).
TEST(SimulationAllocations, DisturbedRunAndTwinAllocateOnlyPerFactorization) {
  const FeModel model(PaperRobot());
  const int n = model.num_cables();
  const GainSchedule schedule = ConstantGainSchedule(
      PaperRobot(), PaperCircle(), IkMethod::kSag, ActuatorKind::kRate, 0.0,
      -3e-3 * Eigen::MatrixXd::Identity(n, n), Eigen::VectorXd::Ones(n), 10);
  const std::vector<Disturbance> disturbances = {ParseDisturbance("impulse:0.5,x,0.1"),
                                                 ParseDisturbance("payload:1,0.2"),
                                                 ParseDisturbance("gust:1,2,3")};
  const Count short_run = CountedRun(model, schedule, 0.5, disturbances);
  const Count long_run = CountedRun(model, schedule, 1.0, disturbances);
  std::printf("disturbed: allocations %ld vs %ld, factorisations %ld vs %ld\n", short_run.allocations,
              long_run.allocations, short_run.factorizations, long_run.factorizations);
  EXPECT_GT(short_run.allocations, 0);
  EXPECT_LE(long_run.allocations - short_run.allocations,
            long_run.factorizations - short_run.factorizations);
}

}  // namespace
}  // namespace cdpm
