# stlio_run: the offline runner's edge logic (sensor config YAML, topic selection, the output
# folder); stlio-run: its command line. The estimator itself is stlio_core.
find_package(CLI11 REQUIRED)
find_package(TBB REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_library(stlio_run STATIC
  src/extrinsic_parse.cpp
  src/run_config.cpp
  src/config_json.cpp
  src/topic_selection.cpp
  src/label_cloud.cpp
  src/odometry_output.cpp
  src/timing_csv.cpp
  src/output_folder.cpp
  src/run_summary.cpp
  src/progress_bar.cpp
  src/error_log.cpp
  src/input_checks.cpp
  src/accel_unit_watch.cpp
  src/scan_outputs.cpp
  src/runner.cpp
  src/scan_processor.cpp
  src/benchmark_frames.cpp
)
target_include_directories(stlio_run PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                     PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(stlio_run
  PUBLIC stlio_core stlio_io stlio_yaml Eigen3::Eigen  # stlio_yaml: ConfigError is its YamlError
  PRIVATE nlohmann_json::nlohmann_json stlio_warnings)

add_executable(stlio-run stlio_run_main.cpp)
target_link_libraries(stlio-run PRIVATE stlio_run CLI11::CLI11 TBB::tbb stlio_warnings stlio_cpu_check
                                stlio_allocator)
