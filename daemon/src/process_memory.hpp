#pragma once
// The process's memory as the kernel and the allocator see it (Linux; jemalloc, glibc's malloc
// or a sanitizer's, as built: cmake/allocator.cmake).
#include <cstdint>

namespace stlio::daemon {

// Resident set (/proc/self/statm), bytes; 0 when unreadable.
uint64_t residentBytes();

// Bytes the program holds from malloc (glibc: every arena, mmapped blocks included; jemalloc:
// stats.allocated). The resident set minus this is what the allocator keeps free for later or
// has not given back, plus code and stacks.
uint64_t heapInUseBytes();

// Gives the allocator's free memory back to the kernel now (glibc malloc_trim: the free pages of
// every arena, not only the top of the heap; jemalloc: a purge of every arena). Call it after a
// large buffer went (a snapshot), off the per-scan path: it takes each arena's lock in turn.
void releaseFreeMemory();

// Seconds of scan time between calls of releaseFreeMemory() that keep the resident set down
// (0: none help): stliod's default `memory_release_period`. glibc, 5 s: a large transient buffer,
// once freed, stays in the arena of the thread that made it, and the resident set drifts up with
// the largest buffers seen. jemalloc, 60 s: it keeps freed pages for reuse (its decay is off,
// run/malloc_tuning.hpp), so the resident set holds the high-water mark of every size class, which
// creeps up over a run (37 -> 43 MB over the heap in the 30-min soak); a purge a minute gives it
// back, and costs the next scan a fault of its buffers' pages once a minute instead of every scan.
double trimPeriodSeconds();

}  // namespace stlio::daemon
