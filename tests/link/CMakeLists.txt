# core/link/: COBS, message round trips, the decoder against malformed input,
# sessions and resynchronisation after a restart of either side.
add_executable(test_link test_cobs.cpp test_messages.cpp test_link_decoder.cpp test_link_session.cpp)
target_compile_options(test_link PRIVATE ${IMBRT_WARNINGS})
target_link_libraries(test_link PRIVATE imbrt_core GTest::gtest_main)
gtest_discover_tests(test_link)
