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

// Whether releaseFreeMemory() now and then keeps the resident set down: with glibc it does (a
// large transient buffer, once freed, stays in the arena of the thread that made it, and the
// resident set drifts up with the largest buffers seen); jemalloc reuses its freed extents by
// size class, so the resident set stays at the working set's high-water mark, and a periodic
// purge would only fault the per-scan buffers in again (run/malloc_tuning.hpp).
bool periodicTrimHelps();

}  // namespace stlio::daemon
