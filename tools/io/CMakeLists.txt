# stlio_io: recordings and files at the edge - ROS 1 bags, PointCloud2 / Livox decoding into
# stlio::Scan, TUM trajectories, PCD maps. ROS and PCL stay private to this library's .cpp files.
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/rosbag_storage.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/pcl_io.cmake)
# ROS 2 bags: MCAP chunks (zstd, lz4 frames) and sqlite3 .db3.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ROS2BAG_DEPS REQUIRED IMPORTED_TARGET libzstd liblz4 sqlite3)

add_library(stlio_io STATIC
  src/messages.cpp
  src/cloud_build.cpp
  src/cloud_layout.cpp
  src/field_access.cpp
  src/field_description.cpp
  src/time_convention.cpp
  src/azimuth_time.cpp
  src/point_cloud_decode.cpp
  src/livox_decode.cpp
  src/ros_livox_msg.cpp
  src/ros_convert.cpp
  src/bag_reader.cpp
  src/bag_structure.cpp
  src/bag_writer.cpp
  src/tum.cpp
  src/pcd_write.cpp
  src/pcd_read.cpp
  src/ros2_bag.cpp
  src/mcap_file.cpp
  src/db3_file.cpp
  src/mcap_writer.cpp
)
target_include_directories(stlio_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(stlio_io
  PUBLIC stlio_core Eigen3::Eigen
  PRIVATE stlio::rosbag_storage stlio::pcl_io PkgConfig::ROS2BAG_DEPS stlio_warnings)
