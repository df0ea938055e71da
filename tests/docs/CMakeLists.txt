# Documents against committed results: every figure the README quotes from
# bench/results/ (campaign survival, blackout sweep, training table) must be
# what the CSV says.
add_executable(test_readme_figures test_readme_figures.cpp)
target_compile_options(test_readme_figures PRIVATE ${IMBRT_WARNINGS})
target_include_directories(test_readme_figures PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(test_readme_figures PRIVATE IMBRT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(test_readme_figures PRIVATE GTest::gtest_main)
gtest_discover_tests(test_readme_figures)

# docs/trainer.md's protocol tables against bench/results/training/.
add_executable(test_trainer_doc_figures test_trainer_doc_figures.cpp)
target_compile_options(test_trainer_doc_figures PRIVATE ${IMBRT_WARNINGS})
target_include_directories(test_trainer_doc_figures PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(test_trainer_doc_figures PRIVATE IMBRT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(test_trainer_doc_figures PRIVATE GTest::gtest_main)
gtest_discover_tests(test_trainer_doc_figures)
