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
