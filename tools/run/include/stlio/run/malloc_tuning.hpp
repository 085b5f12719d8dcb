#pragma once
// Process-wide allocator settings for the programs that run the estimator (stlio-run, stliod).
#include <malloc.h>

namespace stlio::run {

// glibc's malloc only (with jemalloc, cmake/allocator.cmake, this does nothing: jemalloc keeps
// a scan's blocks for reuse and hands pages back after a decay of its own).
// A scan's working vectors are hundreds of kB to a few MB each. By default glibc serves such
// blocks with mmap and returns them on free, so every scan faults every page of them in again
// (5 % of the estimator's time here); below this threshold they are reused from the heap
// instead, which the estimator brings to its working size within its first seconds.
// Larger blocks still come from mmap and go back on free: the static map's snapshots and the
// regrowth of its tables grow with the map, and served from the heap (the threshold was 64 MB)
// each new, larger one needed fresh heap space while the old one's stayed held (stliod's final
// RSS after a 30 min soak: 889 MB then, 729 MB now).
inline void keepFreedMemoryForReuse() {
#ifndef STLIO_WITH_JEMALLOC
  mallopt(M_MMAP_THRESHOLD, 16 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
#endif
}

}  // namespace stlio::run
