# core/ tests: networks against a double-precision reference, fixed point,
# blob reader/loader, and (own executable) zero heap use.
add_library(core_test_support STATIC test_blob_builder.cpp)
target_compile_options(core_test_support PRIVATE ${IMBRT_WARNINGS})
target_link_libraries(core_test_support PUBLIC imbrt_core)

foreach(name test_nn_forward test_fixed_point test_blob_reader test_load_network test_blob_format_spec)
  add_executable(${name} ${name}.cpp)
  target_compile_options(${name} PRIVATE ${IMBRT_WARNINGS})
  target_link_libraries(${name} PRIVATE core_test_support imbrt_core GTest::gtest_main)
  gtest_discover_tests(${name})
endforeach()

add_executable(test_blob_metadata test_blob_metadata.cpp)
target_compile_options(test_blob_metadata PRIVATE ${IMBRT_WARNINGS})
target_compile_definitions(test_blob_metadata PRIVATE IMBRT_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
target_link_libraries(test_blob_metadata PRIVATE core_test_support imbrt_core GTest::gtest_main)
gtest_discover_tests(test_blob_metadata)

# Counts every allocation (allocation_counter.cpp replaces glibc's malloc
# family), so it lives in its own executable; test_control_no_alloc uses it too.
add_executable(test_core_no_heap test_no_heap.cpp allocation_counter.cpp)
target_compile_options(test_core_no_heap PRIVATE ${IMBRT_WARNINGS})
target_link_libraries(test_core_no_heap PRIVATE core_test_support imbrt_core GTest::gtest_main)
if(IMBRT_SANITIZED)
  target_compile_definitions(test_core_no_heap PRIVATE IMBRT_SANITIZED=1)
endif()
gtest_discover_tests(test_core_no_heap)
