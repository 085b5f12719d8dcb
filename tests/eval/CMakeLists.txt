# The pure metrics: no file formats involved.
stlio_add_test(test_eval_metrics
  SOURCES
    test_association.cpp
    test_trajectory_metrics.cpp
    test_relative_error.cpp
    test_label_metrics.cpp
    test_registration_label_metrics.cpp
    test_map_metrics.cpp
  LIBS stlio_eval_metrics)

# Files (bags, PCD, TUM) and the program.
find_package(nlohmann_json 3 REQUIRED)
stlio_add_test(test_eval_files
  SOURCES
    eval_test_files.cpp
    run_program.cpp
    test_label_files.cpp
    test_map_files.cpp
    test_plot_window.cpp
    test_cli.cpp
  LIBS stlio_eval nlohmann_json::nlohmann_json)
target_compile_definitions(test_eval_files PRIVATE
  STLIO_EVAL_PROGRAM="$<TARGET_FILE:stlio-eval>")
add_dependencies(test_eval_files stlio-eval)

# The ATE against an independent NumPy rendering of evo's definitions (skipped without NumPy).
add_test(NAME "test_eval_evo_reference"
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/evo_reference_check.py
          $<TARGET_FILE:stlio-eval> ${CMAKE_CURRENT_BINARY_DIR}/data/evo_reference)
set_tests_properties("test_eval_evo_reference" PROPERTIES SKIP_RETURN_CODE 77)
