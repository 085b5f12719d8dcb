#include "process_memory.hpp"

#include <malloc.h>
#include <unistd.h>

#include <fstream>

// Under a sanitizer, malloc is the sanitizer's: ask its allocator, glibc's arenas are unused.
#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define STLIO_SANITIZER_ALLOCATOR 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define STLIO_SANITIZER_ALLOCATOR 1
#endif
#ifdef STLIO_SANITIZER_ALLOCATOR
#include <sanitizer/allocator_interface.h>
#elif defined(STLIO_WITH_JEMALLOC)
#include <jemalloc/jemalloc.h>

#include <string>
#endif

namespace stlio::daemon {

uint64_t residentBytes() {
  std::ifstream statm("/proc/self/statm");
  uint64_t pages = 0, resident = 0;
  if (!(statm >> pages >> resident)) return 0;
  return resident * static_cast<uint64_t>(sysconf(_SC_PAGESIZE));
}

uint64_t heapInUseBytes() {
#ifdef STLIO_SANITIZER_ALLOCATOR
  return __sanitizer_get_current_allocated_bytes();
#elif defined(STLIO_WITH_JEMALLOC)
  uint64_t epoch = 1;  // jemalloc's statistics are as of the last epoch: move it on first
  size_t size = sizeof(epoch);
  mallctl("epoch", &epoch, &size, &epoch, size);
  size_t allocated = 0;
  size = sizeof(allocated);
  return mallctl("stats.allocated", &allocated, &size, nullptr, 0) == 0 ? allocated : 0;
#else
  const struct mallinfo2 m = mallinfo2();  // sums every arena (glibc 2.33+)
  return m.uordblks + m.hblkhd;
#endif
}

void releaseFreeMemory() {
#ifdef STLIO_SANITIZER_ALLOCATOR
  // The sanitizer's allocator keeps its own quarantine: nothing to ask of it.
#elif defined(STLIO_WITH_JEMALLOC)
  static const std::string purge_all = "arena." + std::to_string(MALLCTL_ARENAS_ALL) + ".purge";
  mallctl(purge_all.c_str(), nullptr, nullptr, nullptr, 0);
#else
  malloc_trim(0);
#endif
}

double trimPeriodSeconds() {
#if defined(STLIO_SANITIZER_ALLOCATOR)
  return 0;  // releaseFreeMemory() does nothing
#elif defined(STLIO_WITH_JEMALLOC)
  return 60;
#else
  return 5;
#endif
}

}  // namespace stlio::daemon
