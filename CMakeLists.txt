cmake_minimum_required(VERSION 3.22)
# C is enabled because PCL's CMake config probes MPI::MPI_C through VTK on Debian 12.
project(stlio VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

option(STLIO_BUILD_TESTS "Build the Catch2 tests" ON)
# Sanitizer builds (own build folder each): tools/sanitize.sh thread|address.
set(STLIO_SANITIZE "" CACHE STRING "Build with -fsanitize=<value> (thread, address,undefined)")
# libFuzzer targets (tests/fuzz, tools/fuzz.sh): clang only; every library is instrumented for
# coverage, the targets link libFuzzer's main.
option(STLIO_FUZZ "Build the libFuzzer targets of tests/fuzz (clang)" OFF)
if(STLIO_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "STLIO_FUZZ needs clang (CMAKE_CXX_COMPILER=clang++)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(STLIO_SANITIZE)
  add_compile_options(-fsanitize=${STLIO_SANITIZE} -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=${STLIO_SANITIZE})
  if(STLIO_SANITIZE MATCHES "thread")
    add_compile_definitions(STLIO_TSAN)
  endif()
endif()

include(cmake/arch.cmake)
include(cmake/allocator.cmake)

# Warnings as errors for project code only: third-party headers are included as SYSTEM.
add_library(stlio_warnings INTERFACE)
target_compile_options(stlio_warnings INTERFACE -Wall -Wextra -Wpedantic -Werror)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)

add_subdirectory(idl)
add_subdirectory(core)
add_subdirectory(tools)
add_subdirectory(daemon)

include(cmake/install.cmake)

if(STLIO_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(STLIO_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
