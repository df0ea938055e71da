# Documents against committed results: every figure the README quotes from
# bench/results/ (campaign survival, blackout sweep, training table) and
# docs/trainer.md's protocol tables must be what the CSVs say.
function(imbrt_doc_test name)
  add_executable(${name} ${name}.cpp)
  target_compile_options(${name} PRIVATE ${IMBRT_WARNINGS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE IMBRT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(${name} PRIVATE GTest::gtest_main)
  gtest_discover_tests(${name})
endfunction()
imbrt_doc_test(test_readme_figures)
imbrt_doc_test(test_trainer_doc_figures)
imbrt_doc_test(test_trained_blob_results)
target_link_libraries(test_trained_blob_results PRIVATE imbrt_core)
imbrt_doc_test(test_own_plant_figures)
imbrt_doc_test(test_pendulum_figures)
