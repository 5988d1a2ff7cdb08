#include "cdpm/design/heap_reuse.h"

#include <cstdlib>  // defines __GLIBC__ where the C library is glibc

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace cdpm {

void KeepFreedHeapMemoryForReuse() {
#if defined(__GLIBC__)
  // Blocks below 32 MiB (glibc's own cap for its adaptive threshold) come from the heap, and
  // a heap gives memory back to the system only when more than 64 MiB at its top is free.
  constexpr int kMmapThreshold = 32 << 20;
  constexpr int kTrimThreshold = 64 << 20;
  mallopt(M_MMAP_THRESHOLD, kMmapThreshold);
  mallopt(M_TRIM_THRESHOLD, kTrimThreshold);
#endif
}

}  // namespace cdpm
