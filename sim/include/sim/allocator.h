// sim/allocator.h: one process-wide setting that keeps World builds cheap; only apps/bench calls it (not --no-tune).
#pragma once

namespace sim {

/// Keeps freed heap memory in the process instead of returning it to the kernel (glibc mallopt:
/// M_TRIM_THRESHOLD 64 MiB, M_MMAP_THRESHOLD 1 MiB). Why: a World holds Box2D's 100 KB stack allocator
/// inline; when a trial's World is freed at the top of the heap, glibc's default 128 KiB trim threshold
/// hands it back with brk/madvise, and the next World faults its pages in again: a build then costs
/// ~330 us instead of ~12 us (measured by `bench` in real generations; see docs/BENCHMARK.md). Results
/// do not depend on it. Call once at the start of main, before threads start; a no-op without glibc.
void configureAllocator();

}  // namespace sim
