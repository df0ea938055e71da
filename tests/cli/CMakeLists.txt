# The imb command line as one convention (docs/cli.md): every subcommand's
# exit codes, error lines that name the file, help texts.
add_executable(test_cli_convention test_cli_convention.cpp)
add_dependencies(test_cli_convention imb)
target_compile_options(test_cli_convention PRIVATE ${IMBRT_WARNINGS})
target_include_directories(test_cli_convention PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(test_cli_convention PRIVATE
  IMB_EXECUTABLE="$<TARGET_FILE:imb>"
  IMB_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
  IMB_TEST_TMP_DIR="${CMAKE_CURRENT_BINARY_DIR}/tmp")
target_link_libraries(test_cli_convention PRIVATE GTest::gtest_main)
gtest_discover_tests(test_cli_convention)

# Every numeric flag and config key through the one numeric parser (docs/cli.md, "Numbers").
add_executable(test_cli_numbers test_cli_numbers.cpp)
add_dependencies(test_cli_numbers imb)
target_compile_options(test_cli_numbers PRIVATE ${IMBRT_WARNINGS})
target_include_directories(test_cli_numbers PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(test_cli_numbers PRIVATE
  IMB_EXECUTABLE="$<TARGET_FILE:imb>"
  IMB_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
  IMB_TEST_TMP_DIR="${CMAKE_CURRENT_BINARY_DIR}/tmp")
target_link_libraries(test_cli_numbers PRIVATE GTest::gtest_main)
gtest_discover_tests(test_cli_numbers)

# The output policy (docs/cli.md): targets that are not regular files, outputs
# that are inputs, lost standard output, incomplete PNGs, leftovers.
add_executable(test_cli_output_policy test_cli_output_policy.cpp)
target_include_directories(test_cli_output_policy PRIVATE ${PROJECT_SOURCE_DIR})
add_dependencies(test_cli_output_policy imb)
target_compile_options(test_cli_output_policy PRIVATE ${IMBRT_WARNINGS})
target_compile_definitions(test_cli_output_policy PRIVATE
  IMB_EXECUTABLE="$<TARGET_FILE:imb>"
  IMB_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
  IMBRT_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/targets/fault_host/scenarios"
  IMB_TEST_TMP_DIR="${CMAKE_CURRENT_BINARY_DIR}/tmp")
target_link_libraries(test_cli_output_policy PRIVATE GTest::gtest_main)
gtest_discover_tests(test_cli_output_policy)

# The input policy (docs/cli.md, "Input policy") through the real imb: directories,
# FIFOs, oversize sparse files and deeply nested TOML refused, naming the file.
add_executable(test_input_policy test_input_policy.cpp)
add_dependencies(test_input_policy imb)
target_compile_options(test_input_policy PRIVATE ${IMBRT_WARNINGS})
target_include_directories(test_input_policy PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(test_input_policy PRIVATE
  IMB_EXECUTABLE="$<TARGET_FILE:imb>"
  IMB_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
  IMB_TEST_TMP_DIR="${CMAKE_CURRENT_BINARY_DIR}/tmp")
target_link_libraries(test_input_policy PRIVATE GTest::gtest_main)
gtest_discover_tests(test_input_policy)

# Every command refuses a blob for another plant or control period (issue 21).
add_executable(test_plant_refusal test_plant_refusal.cpp)
add_dependencies(test_plant_refusal imb)
target_compile_options(test_plant_refusal PRIVATE ${IMBRT_WARNINGS})
target_include_directories(test_plant_refusal PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(test_plant_refusal PRIVATE
  IMB_EXECUTABLE="$<TARGET_FILE:imb>"
  IMB_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
  IMB_TEST_TMP_DIR="${CMAKE_CURRENT_BINARY_DIR}/tmp")
target_link_libraries(test_plant_refusal PRIVATE imb_blob GTest::gtest_main)
gtest_discover_tests(test_plant_refusal)
