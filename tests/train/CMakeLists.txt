# Trainer-area tests: plant, LQR, networks/optimiser, IMB-DDPG components,
# export round trip and a short training run.
file(GLOB IMB_TRAIN_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(train_tests ${IMB_TRAIN_TEST_SOURCES})
target_compile_options(train_tests PRIVATE ${IMBRT_WARNINGS})
target_link_libraries(train_tests PRIVATE imb_train GTest::gtest_main)
target_compile_definitions(train_tests PRIVATE IMB_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
if(IMBRT_SANITIZED)
  # The 40-episode learning test takes minutes under ASan; it runs in the Release suite.
  target_compile_definitions(train_tests PRIVATE IMBRT_SANITIZED=1)
endif()
gtest_discover_tests(train_tests DISCOVERY_TIMEOUT 60)

# A plant added at run time changes the process-wide plant table: its own binary.
add_executable(external_plant_tests external_plant_tests.cpp)
target_compile_options(external_plant_tests PRIVATE ${IMBRT_WARNINGS})
target_link_libraries(external_plant_tests PRIVATE imb_train GTest::gtest_main)
gtest_discover_tests(external_plant_tests DISCOVERY_TIMEOUT 60)
