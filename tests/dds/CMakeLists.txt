# DDS tests run on loopback only, whatever the caller's environment says.
set(STLIO_DDS_TEST_ENV "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/config/cyclonedds-loopback.xml")
stlio_add_test(test_dds SOURCES test_dds_wire.cpp LIBS stlio_dds
               PROPERTIES ENVIRONMENT "${STLIO_DDS_TEST_ENV}")

stlio_add_test(test_ros2_bag
  SOURCES test_ros2_bag.cpp ../run/run_test_data.cpp ../eval/run_program.cpp
  LIBS stlio_dds stlio_io stlio_sim)

find_package(nlohmann_json 3 REQUIRED)
stlio_add_test(test_interop
  SOURCES test_interop.cpp ../eval/run_program.cpp
  LIBS stlio_dds stlio_idl stlio_run nlohmann_json::nlohmann_json
  PROPERTIES ENVIRONMENT "${STLIO_DDS_TEST_ENV}")
