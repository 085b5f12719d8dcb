# stlio_sim: the ground-truth simulator (scene, ray casting, sensors, IMU, scenario YAML).
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

# The built-in scenario is compiled into the binary so that `stlio-sim OUTDIR` works anywhere.
set(STLIO_BUILTIN_SCENARIO ${PROJECT_SOURCE_DIR}/config/scenarios/street_walk.yaml)
file(READ ${STLIO_BUILTIN_SCENARIO} STLIO_BUILTIN_SCENARIO_TEXT)
configure_file(src/builtin_scenario.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/builtin_scenario.cpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${STLIO_BUILTIN_SCENARIO})

add_library(stlio_sim STATIC
  src/shapes.cpp
  src/moving_object.cpp
  src/world.cpp
  src/trajectory.cpp
  src/sensor_model.cpp
  src/imu_model.cpp
  src/sweep.cpp
  src/sweep_format.cpp
  src/scene_generators.cpp
  src/scenario.cpp
  src/simulator.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/builtin_scenario.cpp
)
target_include_directories(stlio_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                     PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(stlio_sim PUBLIC stlio_core stlio_io Eigen3::Eigen
                                PRIVATE stlio_yaml Threads::Threads stlio_warnings)

add_executable(stlio-sim stlio_sim_main.cpp)
target_link_libraries(stlio-sim PRIVATE stlio_sim CLI11::CLI11 stlio_warnings stlio_cpu_check)
