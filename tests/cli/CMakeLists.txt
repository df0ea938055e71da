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
