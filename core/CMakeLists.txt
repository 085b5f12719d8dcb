# stlio_core: the estimator. Plain data in, plain data out: no DDS, no bags, no YAML.
find_package(tsl-robin-map REQUIRED)
find_package(TBB REQUIRED)

# The voxel map's sources are listed in their own file (sets STLIO_VOXEL_MAP_SOURCES / _LIBS).
include(${CMAKE_CURRENT_SOURCE_DIR}/voxel_map_sources.cmake OPTIONAL)

add_library(stlio_core STATIC
  src/imu.cpp
  src/imu_init.cpp
  src/so3.cpp
  src/filter_state.cpp
  src/imu_propagation.cpp
  src/undistort.cpp
  src/voxel_downsample.cpp
  src/iekf_update.cpp
  src/vehicle_prior.cpp
  src/lio.cpp
  src/temporal_window_map.cpp
  src/spatio_temporal_normal.cpp
  src/stability_classifier.cpp
  src/scan_surfaces.cpp
  src/scan_consensus.cpp
  src/temporal_moment_grid.cpp
  src/dbscan.cpp
  src/dynamic_detector.cpp
  src/pose_track.cpp
  src/range_mask.cpp
  src/scan_mapping.cpp
  src/posed_mapping.cpp
  src/short_term_static_map.cpp
  src/point_runs.cpp
  src/static_map.cpp
  src/static_map_fill.cpp
  src/static_map_replica.cpp
  src/label_upsampling.cpp
  src/spatial_consistency.cpp
  src/static_mapping.cpp
  src/long_term_surface.cpp
  src/registration_points.cpp
  src/tracking_health.cpp
  ${STLIO_VOXEL_MAP_SOURCES}
)
target_include_directories(stlio_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                      PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(stlio_core PUBLIC Eigen3::Eigen PRIVATE tsl::robin_map TBB::tbb
                      ${STLIO_VOXEL_MAP_LIBS} stlio_warnings)
