# stlio-kiss: the KISS-ICP speed comparison (issue 9; tools/bench/README.md). Built only when
# STLIO_KISS_ICP_DIR names a KISS-ICP checkout (and STLIO_SOPHUS_DIR a Sophus one): neither is a
# Debian package, and no code of theirs is in this repository. Compiled with this project's
# -march and linked with its allocator, so both odometries run on equal terms.
if(NOT EXISTS "${STLIO_KISS_ICP_DIR}/cpp/kiss_icp/CMakeLists.txt")
  message(FATAL_ERROR "STLIO_KISS_ICP_DIR=${STLIO_KISS_ICP_DIR}: no cpp/kiss_icp/CMakeLists.txt")
endif()
if(NOT EXISTS "${STLIO_SOPHUS_DIR}/sophus/se3.hpp")
  message(FATAL_ERROR "STLIO_SOPHUS_DIR=${STLIO_SOPHUS_DIR}: no sophus/se3.hpp (a Sophus checkout)")
endif()
find_package(CLI11 REQUIRED)

# Sophus is header-only: its target from the checkout, found by KISS-ICP's dependency lookup
# (which then takes the system's Eigen, TBB and robin-map).
add_library(stlio_sophus INTERFACE)
target_include_directories(stlio_sophus SYSTEM INTERFACE "${STLIO_SOPHUS_DIR}")
target_link_libraries(stlio_sophus INTERFACE Eigen3::Eigen)
add_library(Sophus::Sophus ALIAS stlio_sophus)
set(USE_CCACHE OFF)  # the project's launcher applies already
add_subdirectory("${STLIO_KISS_ICP_DIR}/cpp/kiss_icp" "${CMAKE_CURRENT_BINARY_DIR}/kiss_icp"
                 EXCLUDE_FROM_ALL)

add_executable(stlio-kiss stlio_kiss_main.cpp)
target_link_libraries(stlio-kiss PRIVATE kiss_icp_pipeline stlio_run stlio_io CLI11::CLI11
                                         stlio_warnings stlio_allocator)
