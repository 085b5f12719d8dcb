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

// Whether freed pages stay resident until releaseFreeMemory(): glibc's do (a large transient
// buffer, once freed, stays in the arena of the thread that made it, so the resident set drifts
// up with the largest buffers seen unless trimmed now and then); jemalloc hands them back on
// its own, some seconds after their last use, and a periodic purge would only fault them in
// again.
bool freedPagesStayResident();

}  // namespace stlio::daemon
