#pragma once
// Counts heap allocations in a scope, to prove a hot path allocates nothing (docs/style.md:
// Drake's LimitMalloc idea). Linking cdpm_allocation_guard replaces the global operator new and
// delete and, on glibc without a sanitizer, malloc/calloc/realloc/aligned_alloc/posix_memalign
// too — Eigen's dense storage comes from malloc, not operator new.
namespace cdpm::testing {

// Counts every allocation made (by any thread) while it lives. Not nestable.
class AllocationGuard final {
 public:
  AllocationGuard();
  ~AllocationGuard();
  AllocationGuard(const AllocationGuard&) = delete;
  AllocationGuard& operator=(const AllocationGuard&) = delete;
  long count() const;  // allocations so far
};

// True when malloc and friends are counted too (false in sanitizer builds, where malloc belongs
// to the sanitizer and only operator new is counted).
bool AllocationGuardCountsMalloc();

}  // namespace cdpm::testing
