# stlio_yaml: strict YAML map access shared by the simulator's scenarios and the runner's sensor
# configs, so that both report unknown keys and bad values the same way.
add_library(stlio_yaml STATIC
  src/strict_map.cpp
)
target_include_directories(stlio_yaml PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# PUBLIC: strict_map.hpp hands out YAML::Node and Eigen vectors.
target_link_libraries(stlio_yaml PUBLIC yaml-cpp Eigen3::Eigen PRIVATE stlio_warnings)
