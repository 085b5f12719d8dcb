# Tests of the long-term voxel map and the point noise model; included by tests/core/CMakeLists.txt.
# test_voxel_map_bench.cpp holds only hidden ("[.bench]") timing cases.
set(STLIO_VOXEL_MAP_TESTS
  test_point_noise.cpp
  test_voxel_map_fit.cpp
  test_voxel_map.cpp
  test_voxel_map_tree.cpp
  test_voxel_map_forget.cpp
  test_voxel_map_bench.cpp
)
