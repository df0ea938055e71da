# Tests of imb eval / sweep / report and the run-folder reader (the experiment
# harness, tools/experiments). The CLI tests run the built imb binary.
add_executable(experiments_tests run_folder_test.cpp report_test.cpp report_plant_test.cpp report_plot_test.cpp head_to_head_test.cpp eval_test.cpp sweep_plan_test.cpp run_set_test.cpp)
target_compile_options(experiments_tests PRIVATE ${IMBRT_WARNINGS})
target_link_libraries(experiments_tests PRIVATE imb_experiments GTest::gtest_main)
target_compile_definitions(experiments_tests PRIVATE IMB_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
gtest_discover_tests(experiments_tests DISCOVERY_TIMEOUT 60)

add_executable(experiments_cli_tests cli_test.cpp sweep_test.cpp folders_test.cpp)
target_compile_options(experiments_cli_tests PRIVATE ${IMBRT_WARNINGS})
target_link_libraries(experiments_cli_tests PRIVATE imb_experiments GTest::gtest_main)
target_compile_definitions(experiments_cli_tests PRIVATE IMB_EXE="$<TARGET_FILE:imb>")
add_dependencies(experiments_cli_tests imb)
gtest_discover_tests(experiments_cli_tests DISCOVERY_TIMEOUT 60)

# imb sweep --backend slurm against a real one-node Slurm (scripts/slurm-local.sh):
# skipped (77) when no cluster is reachable; `scripts/slurm-local.sh test BUILD_DIR` runs it.
add_test(NAME slurm_sweep_matches_local
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_sweep_test.sh $<TARGET_FILE:imb>)
set_tests_properties(slurm_sweep_matches_local PROPERTIES LABELS slurm SKIP_RETURN_CODE 77 TIMEOUT 300)
