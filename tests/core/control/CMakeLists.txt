# Control-step tests (and core/base's ticks and branch-free helpers): validator, failsafe state machine, actuator
# stage, estimator/step, and a separate executable counting heap allocations.
add_executable(test_control
  ${PROJECT_SOURCE_DIR}/tests/core/base/test_tick.cpp
  ${PROJECT_SOURCE_DIR}/tests/core/base/test_branch_free.cpp
  test_validator.cpp
  test_failsafe.cpp
  test_actuator_stage.cpp
  test_control_step.cpp
  test_latency.cpp
  test_channel_isolation.cpp)
target_compile_options(test_control PRIVATE ${IMBRT_WARNINGS})
target_link_libraries(test_control PRIVATE imbrt_hal GTest::gtest_main)
gtest_discover_tests(test_control)

# Counts every allocation (tests/core/allocation_counter.cpp replaces glibc's
# malloc family), so it lives in its own executable; runs the real networks
# from the committed blobs.
add_executable(test_control_no_alloc test_no_allocation.cpp ${PROJECT_SOURCE_DIR}/tests/core/allocation_counter.cpp)
target_compile_options(test_control_no_alloc PRIVATE ${IMBRT_WARNINGS})
target_compile_definitions(test_control_no_alloc PRIVATE IMB_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
target_link_libraries(test_control_no_alloc PRIVATE imbrt_hal GTest::gtest_main)
if(IMBRT_SANITIZED)
  target_compile_definitions(test_control_no_alloc PRIVATE IMBRT_SANITIZED=1)
endif()
gtest_discover_tests(test_control_no_alloc)
