# The allocator of the programs that run the estimator (stliod, stlio-run): jemalloc by default.
# Measured in stliod's soak (street_walk VLP-16 at 2x, tools/bench/soak.py, tools/bench/README.md):
# with glibc's malloc the resident set ranged 18-55 MB above the heap, between malloc_trim calls;
# with jemalloc, its page decay turned off at start (run/malloc_tuning.hpp: with the decay,
# OS1-128 scans were 14 % slower, faulting their buffers in again) and a purge every 60 s of scan
# time (daemon/src/process_memory.hpp), 20-37 MB; ms per scan the same.
# Sanitizer and fuzz builds keep their sanitizer's allocator.
option(STLIO_JEMALLOC "Link stliod and stlio-run with jemalloc (Debian: libjemalloc-dev)" ON)
add_library(stlio_allocator INTERFACE)
if(STLIO_JEMALLOC AND (STLIO_SANITIZE OR STLIO_FUZZ))
  message(STATUS "stlio: jemalloc off in a sanitizer or fuzz build")
elseif(STLIO_JEMALLOC)
  find_library(STLIO_JEMALLOC_LIBRARY NAMES jemalloc)
  find_path(STLIO_JEMALLOC_INCLUDE_DIR jemalloc/jemalloc.h)
  if(NOT STLIO_JEMALLOC_LIBRARY OR NOT STLIO_JEMALLOC_INCLUDE_DIR)
    message(FATAL_ERROR "jemalloc not found: install libjemalloc-dev (tools/setup.sh does), or "
                        "configure with -DSTLIO_JEMALLOC=OFF to use glibc's malloc")
  endif()
  target_link_libraries(stlio_allocator INTERFACE ${STLIO_JEMALLOC_LIBRARY})
  target_include_directories(stlio_allocator SYSTEM INTERFACE ${STLIO_JEMALLOC_INCLUDE_DIR})
  target_compile_definitions(stlio_allocator INTERFACE STLIO_WITH_JEMALLOC=1)
endif()
