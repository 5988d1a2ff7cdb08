#pragma once
namespace cdpm {
// Tunes the C library's allocator for the design tools' pattern: many short-lived work matrices
// of 0.1–1 MB (complex n × n products, GEMM blocks) allocated and freed per evaluation. glibc's
// defaults serve those from fresh mmap'ed or re-grown pages and return them right after, so
// every evaluation page-faults them in again (min-vibration synthesis: 90 000 faults, 0.5 s of
// system time). Raising the mmap and trim thresholds keeps freed memory in the heap for reuse.
// Results are unchanged: only where memory comes from changes. Call once, before any thread
// starts; a no-op on other C libraries. Peak memory on the paper case: 29.9 -> 30.8 MB.
void KeepFreedHeapMemoryForReuse();
}  // namespace cdpm
