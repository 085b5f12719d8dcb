find_package(Catch2 2.13 REQUIRED)
include(Catch)

# One Catch2 main for every test binary: it is the slowest translation unit to compile.
add_library(stlio_catch_main STATIC catch_main.cpp)
target_link_libraries(stlio_catch_main PUBLIC Catch2::Catch2)

# stlio_add_test(NAME SOURCES ... LIBS ... [PROPERTIES ...]): one test binary, its cases
# registered in CTest (PROPERTIES are set on every case, e.g. FIXTURES_REQUIRED).
function(stlio_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS;PROPERTIES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE stlio_catch_main ${ARG_LIBS} stlio_warnings stlio_cpu_check)
  target_compile_definitions(${name} PRIVATE
    STLIO_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    STLIO_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
    STLIO_TEST_DATA_DIR="${CMAKE_CURRENT_BINARY_DIR}/data")
  catch_discover_tests(${name} TEST_PREFIX "${name}: " PROPERTIES ${ARG_PROPERTIES})
endfunction()

file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/data)

add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(yaml)
add_subdirectory(sim)
add_subdirectory(eval)
add_subdirectory(lio)
add_subdirectory(run)
add_subdirectory(dds)
add_subdirectory(daemon)
add_subdirectory(install)
