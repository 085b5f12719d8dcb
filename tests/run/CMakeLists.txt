# stlio_run: sensor configs, topic selection, output messages, and stlio-run end to end on
# simulated data (stlio_sim as a library, output under STLIO_TEST_DATA_DIR).
find_package(nlohmann_json 3 REQUIRED)
stlio_add_test(test_run
  SOURCES
    test_run_config.cpp
    test_topic_selection.cpp
    test_output_messages.cpp
    run_test_data.cpp
    test_end_to_end.cpp
    test_decode_errors.cpp
    test_cli.cpp
    test_reporting.cpp
    test_dynamic_drag.cpp
    test_given_poses.cpp
    ../eval/run_program.cpp
  LIBS stlio_run stlio_sim stlio_io stlio_eval_metrics yaml-cpp nlohmann_json::nlohmann_json)
target_compile_definitions(test_run PRIVATE STLIO_RUN_PROGRAM="$<TARGET_FILE:stlio-run>")
add_dependencies(test_run stlio-run)
