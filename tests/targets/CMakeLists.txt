# Fault-injection target: the sensor link port, injector statistics, scenario files, and
# end-to-end episodes (stand-in models, and the trained blob when present),
# the campaign's outputs and flags, and the runtime overrides.
add_executable(test_targets
  test_link_sensor_port.cpp
  test_injectors.cpp
  test_scenarios.cpp
  test_episode.cpp
  test_campaign.cpp
  test_bias_campaign.cpp
  test_campaign_duplicates.cpp
  test_campaign_pendulum.cpp
  test_runtime_overrides.cpp
  test_strategy_names.cpp)
target_compile_options(test_targets PRIVATE ${IMBRT_WARNINGS})
target_link_libraries(test_targets PRIVATE imbrt_fault_host imb_campaign imb_blob GTest::gtest_main)
target_compile_definitions(test_targets PRIVATE
  IMBRT_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data" IMBRT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_targets)

# Not a test: writes the synthetic blob for manual campaign runs.
add_executable(make_synthetic_blob make_synthetic_blob.cpp)
target_compile_options(make_synthetic_blob PRIVATE ${IMBRT_WARNINGS})
target_link_libraries(make_synthetic_blob PRIVATE imb_blob)
