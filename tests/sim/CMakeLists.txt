# sim/ tests: the cart-pole plant, LQR, the pendulum against Gymnasium's trace,
# the plant contracts, and the CPU-independent elementary functions.
add_executable(sim_tests plant_test.cpp det_math_test.cpp pendulum_test.cpp plant_concept_test.cpp)
target_compile_definitions(sim_tests PRIVATE IMB_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
target_compile_options(sim_tests PRIVATE ${IMBRT_WARNINGS})
target_link_libraries(sim_tests PRIVATE imbrt_core GTest::gtest_main)
gtest_discover_tests(sim_tests)
