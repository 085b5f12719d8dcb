# stlio::rosbag_storage: Debian's ROS 1 bag library, found without its catkin CMake config.
#
# Why not find_package(rosbag_storage): that config finds pluginlib, whose config loads
# ament_cmake_core, which runs a helper script with the `python3` first on PATH; unless that is
# /usr/bin/python3 (with Debian's ament_package) configure fails ("No module named
# 'ament_package'", seen here with a pyenv python). The headers and libraries sit in fixed Debian
# locations, so plain find_path/find_library is robust and independent of the user's PATH.
#
# The bag headers include pluginlib/class_loader (encryption plugins) and, through them,
# rcpputils/rcutils/ament_index_cpp, which Debian installs one folder deeper
# (/usr/include/<pkg>/<pkg>/...): those folders must be on the include path.

set(_stlio_rosbag_vars)
macro(_stlio_find_header var header)
  find_path(${var} NAMES ${header} PATH_SUFFIXES ${ARGN})
  list(APPEND _stlio_rosbag_vars ${var})
endmacro()
macro(_stlio_find_lib var name)
  find_library(${var} NAMES ${name})
  list(APPEND _stlio_rosbag_vars ${var})
endmacro()

_stlio_find_header(STLIO_ROSBAG_INCLUDE_DIR rosbag/bag.h)
_stlio_find_header(STLIO_ROSCPP_TRAITS_INCLUDE_DIR ros/serialization.h)
_stlio_find_header(STLIO_SENSOR_MSGS_INCLUDE_DIR sensor_msgs/PointCloud2.h)
_stlio_find_header(STLIO_NAV_MSGS_INCLUDE_DIR nav_msgs/Odometry.h)
_stlio_find_header(STLIO_PLUGINLIB_INCLUDE_DIR pluginlib/class_loader.hpp pluginlib)
_stlio_find_header(STLIO_CLASS_LOADER_INCLUDE_DIR class_loader/class_loader.hpp class_loader)
_stlio_find_header(STLIO_RCPPUTILS_INCLUDE_DIR rcpputils/shared_library.hpp rcpputils)
_stlio_find_header(STLIO_RCUTILS_INCLUDE_DIR rcutils/types.h rcutils)
_stlio_find_header(STLIO_AMENT_INDEX_INCLUDE_DIR ament_index_cpp/get_resource.hpp ament_index_cpp)
_stlio_find_header(STLIO_CONSOLE_BRIDGE_INCLUDE_DIR console_bridge/console.h)
_stlio_find_lib(STLIO_ROSBAG_STORAGE_LIBRARY rosbag_storage)
_stlio_find_lib(STLIO_ROSCPP_SERIALIZATION_LIBRARY roscpp_serialization)
_stlio_find_lib(STLIO_ROSTIME_LIBRARY rostime)
_stlio_find_lib(STLIO_CPP_COMMON_LIBRARY cpp_common)
_stlio_find_lib(STLIO_CONSOLE_BRIDGE_LIBRARY console_bridge)
# rosbag's chunk decompressors, for the framing check of compressed chunks (bag_structure.cpp).
_stlio_find_header(STLIO_ROSLZ4_INCLUDE_DIR roslz4/lz4s.h)
_stlio_find_lib(STLIO_ROSLZ4_LIBRARY roslz4)
_stlio_find_header(STLIO_BZIP2_INCLUDE_DIR bzlib.h)
_stlio_find_lib(STLIO_BZIP2_LIBRARY bz2)

foreach(_var IN LISTS _stlio_rosbag_vars)
  if(NOT ${_var})
    message(FATAL_ERROR "stlio_io: ${_var} not found. Install the ROS 1 bag packages with "
                        "`bash tools/setup.sh` (librosbag-storage-dev, libsensor-msgs-dev, "
                        "libnav-msgs-dev).")
  endif()
endforeach()

add_library(stlio_rosbag_storage INTERFACE)
add_library(stlio::rosbag_storage ALIAS stlio_rosbag_storage)
# SYSTEM: ROS' generated headers do not compile warning-free under -Wpedantic -Werror.
target_include_directories(stlio_rosbag_storage SYSTEM INTERFACE
  ${STLIO_ROSBAG_INCLUDE_DIR} ${STLIO_ROSCPP_TRAITS_INCLUDE_DIR} ${STLIO_SENSOR_MSGS_INCLUDE_DIR}
  ${STLIO_NAV_MSGS_INCLUDE_DIR} ${STLIO_PLUGINLIB_INCLUDE_DIR} ${STLIO_CLASS_LOADER_INCLUDE_DIR}
  ${STLIO_RCPPUTILS_INCLUDE_DIR} ${STLIO_RCUTILS_INCLUDE_DIR} ${STLIO_AMENT_INDEX_INCLUDE_DIR}
  ${STLIO_CONSOLE_BRIDGE_INCLUDE_DIR} ${STLIO_ROSLZ4_INCLUDE_DIR} ${STLIO_BZIP2_INCLUDE_DIR})
target_link_libraries(stlio_rosbag_storage INTERFACE
  ${STLIO_ROSBAG_STORAGE_LIBRARY} ${STLIO_ROSCPP_SERIALIZATION_LIBRARY} ${STLIO_ROSTIME_LIBRARY}
  ${STLIO_CPP_COMMON_LIBRARY} ${STLIO_CONSOLE_BRIDGE_LIBRARY} ${STLIO_ROSLZ4_LIBRARY}
  ${STLIO_BZIP2_LIBRARY})
# Same reason as rosbag_storage-extras.cmake: libgpgme on 32-bit targets needs large-file offsets.
if(CMAKE_SIZEOF_VOID_P LESS 8)
  target_compile_definitions(stlio_rosbag_storage INTERFACE _FILE_OFFSET_BITS=64)
endif()
