# The long-term voxel map (VoxelMap-style probabilistic planes) and the LiDAR point noise model;
# included by core/CMakeLists.txt, paths relative to core/.
set(STLIO_VOXEL_MAP_SOURCES
  src/point_noise.cpp
  src/voxel_map.cpp
  src/voxel_map_match.cpp
  src/voxel_map_moments.cpp
  src/voxel_map_tree.cpp
)
find_package(tsl-robin-map REQUIRED)
set(STLIO_VOXEL_MAP_LIBS tsl::robin_map)
