# stlio_core: the estimator. Plain data in, plain data out: no DDS, no bags, no YAML.
add_library(stlio_core STATIC
  src/imu.cpp
  src/imu_init.cpp
  src/strapdown.cpp
)
target_include_directories(stlio_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(stlio_core PUBLIC Eigen3::Eigen PRIVATE stlio_warnings)
