# stliod: config and pipeline tests (no DDS) and the end-to-end cases over loopback DDS with
# stlio-replay and stlio-record as separate processes.
find_package(TBB REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
set(STLIO_DAEMON_TEST_ENV
    "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/config/cyclonedds-loopback.xml")
stlio_add_test(test_daemon_pipeline
  SOURCES test_pipeline.cpp test_input_checks.cpp test_daemon_config.cpp ../run/run_test_data.cpp
  LIBS stlio_daemon stlio_sim stlio_io TBB::tbb)

stlio_add_test(test_daemon_e2e
  SOURCES test_dds_end_to_end.cpp test_daemon_process.cpp background_process.cpp ../run/run_test_data.cpp
          ../eval/run_program.cpp test_dds_security.cpp
  LIBS stlio_record stlio_dds stlio_run stlio_sim stlio_io nlohmann_json::nlohmann_json
  PROPERTIES ENVIRONMENT "${STLIO_DAEMON_TEST_ENV}")
target_compile_definitions(test_daemon_e2e PRIVATE
  STLIO_RUN_PROGRAM="$<TARGET_FILE:stlio-run>"
  STLIO_DAEMON_PROGRAM="$<TARGET_FILE:stliod>"
  STLIO_REPLAY_PROGRAM="$<TARGET_FILE:stlio-replay>"
  STLIO_RECORD_PROGRAM="$<TARGET_FILE:stlio-record>")
add_dependencies(test_daemon_e2e stlio-run stliod stlio-replay stlio-record)
