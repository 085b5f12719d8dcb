#include "process_memory.hpp"

#include <malloc.h>
#include <unistd.h>

#include <fstream>

namespace stlio::daemon {

uint64_t residentBytes() {
  std::ifstream statm("/proc/self/statm");
  uint64_t pages = 0, resident = 0;
  if (!(statm >> pages >> resident)) return 0;
  return resident * static_cast<uint64_t>(sysconf(_SC_PAGESIZE));
}

uint64_t heapInUseBytes() {
  const struct mallinfo2 m = mallinfo2();  // sums every arena (glibc 2.33+)
  return m.uordblks + m.hblkhd;
}

void releaseFreeMemory() { malloc_trim(0); }

}  // namespace stlio::daemon
