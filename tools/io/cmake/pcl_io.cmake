# stlio::pcl_io: PCL's PCD reader (pcl_io + pcl_common), found without find_package(PCL).
#
# Why not find_package(PCL COMPONENTS io common): on Debian 12 that config drags in VTK (and
# through it MPI, Qt, OpenNI) - ~10 s of configure time and ~40 VTK/Qt libraries appended to the
# link line of every target that links stlio_io, just to read PCD files. libpcl_io.so already
# records its own runtime dependencies, so linking the two shared libraries directly is enough.
find_path(STLIO_PCL_INCLUDE_DIR NAMES pcl/io/pcd_io.h
          PATH_SUFFIXES pcl-1.15 pcl-1.14 pcl-1.13 pcl-1.12 pcl-1.11 pcl-1.10)
find_library(STLIO_PCL_IO_LIBRARY NAMES pcl_io)
find_library(STLIO_PCL_COMMON_LIBRARY NAMES pcl_common)
foreach(_var STLIO_PCL_INCLUDE_DIR STLIO_PCL_IO_LIBRARY STLIO_PCL_COMMON_LIBRARY)
  if(NOT ${_var})
    message(FATAL_ERROR "stlio_io: ${_var} not found. Install libpcl-dev (bash tools/setup.sh).")
  endif()
endforeach()

add_library(stlio_pcl_io INTERFACE)
add_library(stlio::pcl_io ALIAS stlio_pcl_io)
target_include_directories(stlio_pcl_io SYSTEM INTERFACE ${STLIO_PCL_INCLUDE_DIR})
target_link_libraries(stlio_pcl_io INTERFACE ${STLIO_PCL_IO_LIBRARY} ${STLIO_PCL_COMMON_LIBRARY}
                                             Eigen3::Eigen)
