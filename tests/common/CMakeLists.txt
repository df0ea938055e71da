# Shared host helpers (tools/common): whole-or-nothing output files, running
# programs without a shell, provenance (build commit, CPU name).
add_executable(test_common test_atomic_file.cpp test_output_policy.cpp test_run_program.cpp test_provenance.cpp
                           test_folder_lock.cpp)
target_compile_options(test_common PRIVATE ${IMBRT_WARNINGS})
target_compile_definitions(test_common PRIVATE IMBRT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           IMB_TEST_TMP_DIR="${CMAKE_CURRENT_BINARY_DIR}/tmp")
target_link_libraries(test_common PRIVATE imb_common GTest::gtest_main)
gtest_discover_tests(test_common)

# The input policy (tools/common/input_file.hpp, the TOML nesting bound, naming_file).
add_executable(test_input_file test_input_file.cpp)
target_compile_options(test_input_file PRIVATE ${IMBRT_WARNINGS})
target_compile_definitions(test_input_file PRIVATE IMBRT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           IMB_TEST_TMP_DIR="${CMAKE_CURRENT_BINARY_DIR}/tmp")
target_link_libraries(test_input_file PRIVATE imb_common GTest::gtest_main)
gtest_discover_tests(test_input_file)

# The one numeric parser and the escaping of user strings in error lines.
add_executable(test_number_parse test_number_parse.cpp)
target_compile_options(test_number_parse PRIVATE ${IMBRT_WARNINGS})
target_link_libraries(test_number_parse PRIVATE imb_common GTest::gtest_main)
gtest_discover_tests(test_number_parse)
