#pragma once
// Process-wide allocator settings for the programs that run the estimator (stlio-run, stliod).
#include <malloc.h>

#ifdef STLIO_WITH_JEMALLOC
#include <jemalloc/jemalloc.h>
#include <sys/types.h>

#include <string>
#endif

namespace stlio::run {

// A scan's working vectors are hundreds of kB to tens of MB each, allocated and freed every scan.
// jemalloc (cmake/allocator.cmake) hands freed pages back to the kernel on a decay of 10 s by
// default, a share at a time, and the next scans fault them in again (8.5 us a page here):
// OS1-128 took 28.2 instead of 24.7 ms per scan. With the decay off it keeps them for reuse
// (24.9 ms); stliod purges after its large one-off frees and once a minute
// (daemon/src/process_memory.hpp).
// glibc: by default it serves such blocks with mmap and returns them on free, so every scan
// faults every page of them in again (5 % of the estimator's time here); below this threshold
// they are reused from the heap instead, which the estimator brings to its working size within
// its first seconds. Larger blocks still come from mmap and go back on free: the static map's
// snapshots and the regrowth of its tables grow with the map, and served from the heap (the
// threshold was 64 MB) each new, larger one needed fresh heap space while the old one's stayed
// held (stliod's final RSS after a 30 min soak: 889 MB then, 729 MB now).
inline void keepFreedMemoryForReuse() {
#ifdef STLIO_WITH_JEMALLOC
  ssize_t never = -1;
  for (const char* key : {"arenas.dirty_decay_ms", "arenas.muzzy_decay_ms"})  // arenas made later
    mallctl(key, nullptr, nullptr, &never, sizeof never);
  unsigned arenas = 0;
  size_t size = sizeof arenas;
  if (mallctl("arenas.narenas", &arenas, &size, nullptr, 0) != 0) return;
  for (unsigned i = 0; i < arenas; ++i)  // and those there are (initialised or not: ignored)
    for (const char* decay : {".dirty_decay_ms", ".muzzy_decay_ms"})
      mallctl(("arena." + std::to_string(i) + decay).c_str(), nullptr, nullptr, &never,
              sizeof never);
#else
  mallopt(M_MMAP_THRESHOLD, 16 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
#endif
}

}  // namespace stlio::run
