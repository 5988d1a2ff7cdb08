// Proves the hot path allocates nothing (style.md: Drake's LimitMalloc idea). This binary replaces
// the global operator new/delete and, on glibc without a sanitizer, malloc/calloc/realloc too —
// Eigen allocates through malloc, not operator new — counting every allocation made while a
// guard is active.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "cdpm/runtime/schedule_interpolator.h"
#include "cdpm/runtime/vibration_controller.h"
#include "runtime/schedule_fixtures.h"

namespace {

std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};

void Count() {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
}

#if defined(__SANITIZE_ADDRESS__)
#define CDPM_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(memory_sanitizer)
#define CDPM_SANITIZED 1
#endif
#endif

#if !defined(CDPM_SANITIZED) && defined(__GLIBC__)
#define CDPM_COUNT_MALLOC 1
#endif

}  // namespace

#ifdef CDPM_COUNT_MALLOC
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);

void* malloc(std::size_t size) {
  Count();
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) {
  Count();
  return __libc_calloc(count, size);
}
void* realloc(void* p, std::size_t size) {
  Count();
  return __libc_realloc(p, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  Count();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  Count();
  *out = __libc_memalign(alignment, size);
  return *out == nullptr ? 12 /* ENOMEM */ : 0;
}
void free(void* p) { __libc_free(p); }
}
#endif

// operator new always counts; with the malloc hooks it would count twice, so it bypasses them.
namespace {
void* RawAllocate(std::size_t size) {
  Count();
#ifdef CDPM_COUNT_MALLOC
  void* p = __libc_malloc(size == 0 ? 1 : size);
#else
  void* p = std::malloc(size == 0 ? 1 : size);
#endif
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
void RawFree(void* p) noexcept {
#ifdef CDPM_COUNT_MALLOC
  __libc_free(p);
#else
  std::free(p);
#endif
}
}  // namespace

void* operator new(std::size_t size) { return RawAllocate(size); }
void* operator new[](std::size_t size) { return RawAllocate(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return RawAllocate(size);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t size, const std::nothrow_t& tag) noexcept { return operator new(size, tag); }
void operator delete(void* p) noexcept { RawFree(p); }
void operator delete[](void* p) noexcept { RawFree(p); }
void operator delete(void* p, std::size_t) noexcept { RawFree(p); }
void operator delete[](void* p, std::size_t) noexcept { RawFree(p); }

namespace cdpm {
namespace {

// Counts the allocations made during its lifetime.
class AllocationGuard final {
 public:
  AllocationGuard() {
    g_allocations = 0;
    g_counting = true;
  }
  ~AllocationGuard() { g_counting = false; }
  long count() const { return g_allocations.load(); }
};

TEST(Allocation, TheGuardSeesOperatorNewAndEigen) {
  long with_new = 0;
  {
    AllocationGuard guard;
    std::vector<int> v(100);
    v[3] = 1;
    with_new = guard.count();
  }
  EXPECT_GE(with_new, 1);
#ifdef CDPM_COUNT_MALLOC
  long with_eigen = 0;
  {
    AllocationGuard guard;
    Eigen::VectorXd v = Eigen::VectorXd::Random(64);
    v[0] = 1;
    with_eigen = guard.count();
  }
  EXPECT_GE(with_eigen, 1);
#else
  GTEST_SKIP() << "sanitizer build: malloc belongs to the sanitizer, only operator new is counted";
#endif
}

TEST(Allocation, EvaluateAndStepAllocateNothing) {
  for (const Interpolation method : {Interpolation::kLinear, Interpolation::kPchip}) {
    for (const ActuatorKind actuator : {ActuatorKind::kRate, ActuatorKind::kLength}) {
      for (const bool periodic : {true, false}) {
        ScheduleData data = testing::CircleExample(64, actuator, method);
        data.periodic = periodic;
        data.s_max = periodic ? 10.0 : data.samples.back().s;
        const GainSchedule schedule = GainSchedule::FromData(data);
        ScheduleWorkspace workspace(schedule);
        ScheduleEvaluation out(schedule);
        ControllerOptions options;
        options.command_max = 1e-3;
        options.command_min = -1e-3;
        VibrationController controller(schedule, options);
        const Eigen::Vector4d tensions = data.samples[0].tensions_ref + Eigen::Vector4d(5, -3, 2, 50);
        const Eigen::Vector4d offsets(0.01, 0.0, -0.01, 0.02);
        Eigen::Vector4d command;
        Eigen::VectorXd dynamic_command(4);
        double sum = 0.0;
        long count = 0;
        {
          AllocationGuard guard;
          // In order, backwards, far outside the range, non-finite: every branch of the search.
          for (int i = -200; i < 1200; ++i) {
            const double s = i < 1000 ? 0.0117 * i : 1e3 * (i - 1000);
            Evaluate(schedule, s, &workspace, &out);
            sum += out.K_T(1, 0);
            controller.Step(s, tensions, offsets, command);
            controller.Step(-s, tensions, offsets, dynamic_command);
            sum += command[0] + dynamic_command[3];
          }
          Evaluate(schedule, std::nan(""), &workspace, &out);
          controller.Step(std::nan(""), tensions, offsets, command);
          count = guard.count();
        }
        EXPECT_EQ(count, 0) << InterpolationName(method) << " " << ActuatorKindName(actuator)
                            << (periodic ? " periodic" : "");
        EXPECT_TRUE(std::isfinite(sum));
      }
    }
  }
}

}  // namespace
}  // namespace cdpm
