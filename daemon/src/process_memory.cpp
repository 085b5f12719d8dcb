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
#else
  const struct mallinfo2 m = mallinfo2();  // sums every arena (glibc 2.33+)
  return m.uordblks + m.hblkhd;
#endif
}

void releaseFreeMemory() { malloc_trim(0); }

}  // namespace stlio::daemon
