# Tests of imb eval / sweep / report and the run-folder reader (report helper).
# Linked against imb_train, which holds the code under test; the CLI tests run
# the built imb binary.
add_executable(report_tests run_folder_test.cpp report_test.cpp eval_test.cpp sweep_plan_test.cpp run_set_test.cpp)
target_compile_options(report_tests PRIVATE ${IMBRT_WARNINGS})
target_link_libraries(report_tests PRIVATE imb_train GTest::gtest_main)
target_compile_definitions(report_tests PRIVATE IMB_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
gtest_discover_tests(report_tests DISCOVERY_TIMEOUT 60)

add_executable(report_cli_tests cli_test.cpp sweep_test.cpp)
target_compile_options(report_cli_tests PRIVATE ${IMBRT_WARNINGS})
target_link_libraries(report_cli_tests PRIVATE imb_train GTest::gtest_main)
target_compile_definitions(report_cli_tests PRIVATE IMB_EXE="$<TARGET_FILE:imb>")
add_dependencies(report_cli_tests imb)
gtest_discover_tests(report_cli_tests DISCOVERY_TIMEOUT 60)

# imb sweep --backend slurm against a real one-node Slurm (scripts/slurm-local.sh):
# skipped (77) when no cluster is reachable; `scripts/slurm-local.sh test BUILD_DIR` runs it.
add_test(NAME slurm_sweep_matches_local
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_sweep_test.sh $<TARGET_FILE:imb>)
set_tests_properties(slurm_sweep_matches_local PROPERTIES LABELS slurm SKIP_RETURN_CODE 77 TIMEOUT 300)
