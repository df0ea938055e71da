# core/ tests, one sub-folder per core/ folder: base (ticks), nn (networks
# against a double-precision reference, fixed point), blob (reader, loader,
# format spec, metadata), control (validator, failsafe, step); zero heap use
# of the whole core in its own executable.
add_library(core_test_support STATIC blob/test_blob_builder.cpp)
target_compile_options(core_test_support PRIVATE ${IMBRT_WARNINGS})
target_link_libraries(core_test_support PUBLIC imbrt_core)

foreach(src nn/test_nn_forward nn/test_dense_packet nn/test_fixed_point blob/test_blob_reader blob/test_load_network blob/test_blob_format_spec
            blob/test_in_place)
  get_filename_component(name ${src} NAME)
  add_executable(${name} ${src}.cpp)
  target_compile_options(${name} PRIVATE ${IMBRT_WARNINGS})
  target_link_libraries(${name} PRIVATE core_test_support imbrt_core GTest::gtest_main)
  gtest_discover_tests(${name})
endforeach()

foreach(name test_blob_metadata test_blob_ve_bound)
  add_executable(${name} blob/${name}.cpp)
  target_compile_options(${name} PRIVATE ${IMBRT_WARNINGS})
  target_compile_definitions(${name} PRIVATE IMBRT_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
  target_link_libraries(${name} PRIVATE core_test_support imbrt_core GTest::gtest_main)
  gtest_discover_tests(${name})
endforeach()

# Counts every allocation (allocation_counter.cpp replaces glibc's malloc
# family), so it lives in its own executable; test_control_no_alloc uses it too.
add_executable(test_core_no_heap test_no_heap.cpp allocation_counter.cpp)
target_compile_options(test_core_no_heap PRIVATE ${IMBRT_WARNINGS})
target_link_libraries(test_core_no_heap PRIVATE core_test_support imbrt_core GTest::gtest_main)
if(IMBRT_SANITIZED)
  target_compile_definitions(test_core_no_heap PRIVATE IMBRT_SANITIZED=1)
endif()
gtest_discover_tests(test_core_no_heap)

add_subdirectory(control)
