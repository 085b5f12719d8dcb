#pragma once
// Process-wide allocator settings for the programs that run the estimator (stlio-run, stliod).
#include <malloc.h>

namespace stlio::run {

// A scan's working vectors are hundreds of kB each. By default glibc serves such blocks with
// mmap and returns them on free, so every scan faults every page of them in again (5 % of the
// estimator's time here); with these thresholds they are reused from the heap instead. The heap
// then stays at its peak, which the estimator reaches within its first seconds.
inline void keepFreedMemoryForReuse() {
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
}

}  // namespace stlio::run
