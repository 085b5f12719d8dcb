include(${CMAKE_CURRENT_SOURCE_DIR}/voxel_map_tests.cmake OPTIONAL)
find_package(TBB REQUIRED)
stlio_add_test(test_core
  SOURCES test_imu_units.cpp test_imu_init.cpp test_filter_pieces.cpp
          test_temporal_window_map.cpp test_spatio_temporal_normal.cpp
          test_temporal_moment_grid.cpp test_stability_classifier.cpp
          test_dbscan.cpp test_short_term_static_map.cpp test_static_map.cpp
          test_spatial_consistency.cpp test_static_mapping_scenes.cpp test_label_upsampling.cpp
          test_long_term_surface.cpp test_chunked_storage.cpp test_vehicle_prior.cpp
          ${STLIO_VOXEL_MAP_TESTS}
  LIBS stlio_core TBB::tbb)
# test_chunked_storage.cpp tests the core's private storage headers.
target_include_directories(test_core PRIVATE ${PROJECT_SOURCE_DIR}/core/src)
