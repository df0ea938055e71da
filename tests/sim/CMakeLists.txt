# sim/ tests: the cart-pole plant, LQR, and the CPU-independent elementary functions.
add_executable(sim_tests plant_test.cpp det_math_test.cpp)
target_compile_options(sim_tests PRIVATE ${IMBRT_WARNINGS})
target_link_libraries(sim_tests PRIVATE imbrt_core GTest::gtest_main)
gtest_discover_tests(sim_tests)
