# stliod and its pieces: stlio_dds (typed DDS endpoints, shared with stlio-replay/-record) and
# stlio_daemon (config, the lock-free pipeline, the DDS publisher).
add_subdirectory(dds)

find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)

add_library(stlio_daemon STATIC
  src/daemon_config.cpp
  src/pipeline.cpp
  src/dds_publisher.cpp
  src/map_snapshots.cpp
  src/process_memory.cpp
)
target_include_directories(stlio_daemon PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                        PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(stlio_daemon PUBLIC stlio_dds stlio_run stlio_core Threads::Threads stlio_allocator
                                   PRIVATE stlio_yaml stlio_warnings)

add_executable(stliod stliod_main.cpp)
target_link_libraries(stliod PRIVATE stlio_daemon CLI11::CLI11 PkgConfig::SYSTEMD stlio_warnings stlio_cpu_check)
