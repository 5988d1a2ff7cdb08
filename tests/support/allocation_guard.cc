#include "support/allocation_guard.h"

#include <atomic>
#include <cstdlib>
#include <new>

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

namespace cdpm::testing {

AllocationGuard::AllocationGuard() {
  g_allocations = 0;
  g_counting = true;
}
AllocationGuard::~AllocationGuard() { g_counting = false; }
long AllocationGuard::count() const { return g_allocations.load(); }

bool AllocationGuardCountsMalloc() {
#ifdef CDPM_COUNT_MALLOC
  return true;
#else
  return false;
#endif
}

}  // namespace cdpm::testing
