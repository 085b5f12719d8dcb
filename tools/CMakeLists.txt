# The edges: file formats and offline tools. Each subfolder is one static library plus its programs.
add_subdirectory(io)
add_subdirectory(yaml)
add_subdirectory(sim)
add_subdirectory(eval)
add_subdirectory(baseline)
add_subdirectory(run)
add_subdirectory(replay)
add_subdirectory(record)

# Optional: KISS-ICP built from a checkout, for the speed comparison (tools/bench/README.md).
set(STLIO_KISS_ICP_DIR "" CACHE PATH "a KISS-ICP checkout: builds stlio-kiss (none when empty)")
set(STLIO_SOPHUS_DIR "" CACHE PATH "a Sophus checkout (header-only), needed by stlio-kiss")
if(STLIO_KISS_ICP_DIR)
  add_subdirectory(bench/kiss_icp)
endif()
