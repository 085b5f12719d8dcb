# libFuzzer targets of the inputs stlio takes from outside: DDS payloads, recordings, configs.
# Built by tools/fuzz.sh (clang, -DSTLIO_FUZZ=ON -DSTLIO_SANITIZE=address,undefined).
function(stlio_fuzz_target name source)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${ARGN} stlio_warnings stlio_cpu_check)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

stlio_fuzz_target(fuzz_pointcloud2 fuzz_pointcloud2.cpp stlio_dds stlio_io)
stlio_fuzz_target(fuzz_livox fuzz_livox.cpp stlio_dds stlio_io)
stlio_fuzz_target(fuzz_mcap fuzz_ros2_bag.cpp stlio_io)
stlio_fuzz_target(fuzz_db3 fuzz_ros2_bag.cpp stlio_io)
target_compile_definitions(fuzz_db3 PRIVATE FUZZ_DB3)
stlio_fuzz_target(fuzz_ros1_bag fuzz_ros1_bag.cpp stlio_io)
stlio_fuzz_target(fuzz_run_config fuzz_run_config.cpp stlio_run)
stlio_fuzz_target(fuzz_daemon_config fuzz_daemon_config.cpp stlio_daemon)
target_compile_definitions(fuzz_daemon_config PRIVATE
  STLIO_FUZZ_SENSOR_CONFIG="${PROJECT_SOURCE_DIR}/config/sensors/vlp16.yaml")

add_executable(fuzz_seeds fuzz_seeds.cpp)
# The .db3 seed is written with sqlite3 itself.
find_package(PkgConfig REQUIRED)
pkg_check_modules(FUZZ_SEED_SQLITE REQUIRED IMPORTED_TARGET sqlite3)
target_link_libraries(fuzz_seeds PRIVATE stlio_dds stlio_io PkgConfig::FUZZ_SEED_SQLITE
                                         stlio_warnings stlio_cpu_check)
