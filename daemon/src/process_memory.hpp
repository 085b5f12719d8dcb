#pragma once
// The process's memory as the kernel and the allocator see it (Linux, glibc).
#include <cstdint>

namespace stlio::daemon {

// Resident set (/proc/self/statm), bytes; 0 when unreadable.
uint64_t residentBytes();

// Bytes the program holds from malloc (every arena, mmapped blocks included). The resident set
// minus this is what the allocator keeps free for later or has not given back.
uint64_t heapInUseBytes();

// Gives the allocator's free memory back to the kernel (glibc malloc_trim: the free pages of
// every arena, not only the top of the heap). A large transient buffer, once freed, otherwise
// stays resident in the arena of the thread that made it, and glibc's sliding mmap threshold
// makes later ones come from the arenas too: the resident set then drifts up with the largest
// buffers seen, whatever the maps hold. Takes each arena's lock in turn: call it off the
// per-scan path.
void releaseFreeMemory();

}  // namespace stlio::daemon
