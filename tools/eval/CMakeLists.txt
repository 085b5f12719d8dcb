# stlio_eval_metrics: the evaluator's pure math (Eigen and a hash grid, no file formats).
find_package(tsl-robin-map REQUIRED)

add_library(stlio_eval_metrics STATIC
  src/pose.cpp
  src/association.cpp
  src/alignment.cpp
  src/statistics.cpp
  src/relative_error.cpp
  src/trajectory_metrics.cpp
  src/label_metrics.cpp
  src/point_hash_grid.cpp
  src/map_metrics.cpp
)
target_include_directories(stlio_eval_metrics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(stlio_eval_metrics PUBLIC Eigen3::Eigen tsl::robin_map PRIVATE stlio_warnings)
# GCC 12 with AVX (STLIO_ARCH=auto on x86-64) warns of an out-of-bounds packet load inside
# Eigen::umeyama that Eigen's own size checks rule out: a false positive in a system header.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(src/alignment.cpp PROPERTIES COMPILE_OPTIONS -Wno-array-bounds)
endif()

# stlio_eval: the metrics fed from files (TUM, bags, PCD via stlio_io), the report and the plot.
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)

add_library(stlio_eval STATIC
  src/trajectory_files.cpp
  src/label_files.cpp
  src/map_files.cpp
  src/evaluation.cpp
  src/report_json.cpp
  src/report_table.cpp
  src/plot.cpp
  src/plot_window.cpp
)
target_link_libraries(stlio_eval
  PUBLIC stlio_eval_metrics stlio_io
  PRIVATE nlohmann_json::nlohmann_json fmt::fmt stlio_warnings)

add_executable(stlio-eval stlio_eval_main.cpp)
target_link_libraries(stlio-eval PRIVATE stlio_eval CLI11::CLI11 stlio_warnings stlio_cpu_check)
