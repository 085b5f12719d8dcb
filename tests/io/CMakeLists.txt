# stlio_io tests. The reference data comes from an independent implementation: Debian's
# python3-rosbag/genpy/numpy run by write_reference_bags.py.
#
# The reference bags are written at build time (a custom command the test binary depends on)
# rather than by a CTest fixture: they then exist before any test starts, whatever `ctest -j`
# schedules, and are rewritten only when the scripts or the real recording change.
set(STLIO_REFERENCE_PYTHON /usr/bin/python3 CACHE FILEPATH
    "Debian's python3 with python3-rosbag and genpy (not a pyenv/venv python)")

set(_io_ref_dir ${CMAKE_CURRENT_BINARY_DIR}/data/reference)
get_filename_component(_io_luminar ${PROJECT_SOURCE_DIR}/../shared/realdata/luminar-5scans.bag
                       ABSOLUTE)
if(NOT EXISTS ${_io_luminar})
  # test_luminar then fails with a message naming the missing file; the rest still runs.
  message(WARNING "stlio io tests: ${_io_luminar} not found")
  set(_io_luminar_arg none)
  set(_io_luminar)
else()
  set(_io_luminar_arg ${_io_luminar})
endif()
set(_io_scripts
  ${CMAKE_CURRENT_SOURCE_DIR}/write_reference_bags.py
  ${CMAKE_CURRENT_SOURCE_DIR}/reference_common.py
  ${CMAKE_CURRENT_SOURCE_DIR}/reference_clouds.py)
# -E: ignore PYTHONPATH/PYTHONHOME of whatever environment runs the build; -B: no __pycache__
# in the source tree.
add_custom_command(
  OUTPUT ${_io_ref_dir}/manifest.txt ${_io_ref_dir}/luminar.expected
  COMMAND ${STLIO_REFERENCE_PYTHON} -E -B ${CMAKE_CURRENT_SOURCE_DIR}/write_reference_bags.py
          generate ${_io_ref_dir} ${_io_luminar_arg}
  DEPENDS ${_io_scripts} ${_io_luminar}
  COMMENT "Writing reference bags with python3-rosbag (tests/io/write_reference_bags.py)"
  VERBATIM)
add_custom_target(stlio_io_reference_data DEPENDS ${_io_ref_dir}/manifest.txt)

stlio_add_test(test_io
  SOURCES
    test_reference_bags.cpp
    test_luminar.cpp
    test_decode_malformed.cpp
    test_decode_synthetic.cpp
    test_cloud_layout.cpp
    test_bag_roundtrip.cpp
    test_tum_pcd.cpp
    test_imu_convert.cpp
  LIBS stlio_io stlio::rosbag_storage)
add_dependencies(test_io stlio_io_reference_data)
target_compile_definitions(test_io PRIVATE
  STLIO_REFERENCE_PYTHON="${STLIO_REFERENCE_PYTHON}"
  STLIO_IO_TEST_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/data)
