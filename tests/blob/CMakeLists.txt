# Blob-tool tests: codec round trips through core's reader, quantizer bounds,
# to-c output compiled in, and the built imb CLI end to end.
set(IMB_BLOB_TEST_DATA ${PROJECT_SOURCE_DIR}/tests/data)
set(IMB_BLOB_TEST_TMP ${CMAKE_CURRENT_BINARY_DIR}/tmp)

add_library(blob_test_support STATIC blob_test_util.cpp)
target_link_libraries(blob_test_support PUBLIC imb_blob)
target_compile_definitions(blob_test_support PUBLIC
  IMB_TEST_DATA_DIR="${IMB_BLOB_TEST_DATA}" IMB_TEST_TMP_DIR="${IMB_BLOB_TEST_TMP}")

foreach(name test_codec test_quantizer test_csv_input)
  add_executable(${name} ${name}.cpp)
  target_compile_options(${name} PRIVATE ${IMBRT_WARNINGS})
  target_link_libraries(${name} PRIVATE blob_test_support GTest::gtest_main)
  gtest_discover_tests(${name})
endforeach()

# The ONNX reader/writer and SHA-256; builds its models with Debian's ONNX protobuf classes.
add_executable(test_onnx test_onnx.cpp)
target_compile_options(test_onnx PRIVATE ${IMBRT_WARNINGS})
target_link_libraries(test_onnx PRIVATE blob_test_support onnx_proto protobuf::libprotobuf GTest::gtest_main)
gtest_discover_tests(test_onnx)

# to-c: the built imb embeds the example blob at build time; the test compiles
# the generated source and compares the array with the file.
set(IMB_TO_C_OUT ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_custom_command(
  OUTPUT ${IMB_TO_C_OUT}/example_blob_embedded.cpp ${IMB_TO_C_OUT}/example_blob_embedded.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${IMB_TO_C_OUT}
  COMMAND $<TARGET_FILE:imb> blob to-c ${IMB_BLOB_TEST_DATA}/example_actor_float.imb
          --name example_blob --out ${IMB_TO_C_OUT}/example_blob_embedded.cpp
  DEPENDS imb ${IMB_BLOB_TEST_DATA}/example_actor_float.imb
  COMMENT "imb blob to-c example_actor_float.imb"
  VERBATIM)
add_executable(test_to_c test_to_c.cpp ${IMB_TO_C_OUT}/example_blob_embedded.cpp)
target_include_directories(test_to_c PRIVATE ${IMB_TO_C_OUT})
target_compile_options(test_to_c PRIVATE ${IMBRT_WARNINGS})
target_link_libraries(test_to_c PRIVATE blob_test_support GTest::gtest_main)
gtest_discover_tests(test_to_c)

# The same generated source must also be valid C11 (firmware is often C).
find_program(IMB_HOST_CC NAMES cc gcc)
if(IMB_HOST_CC)
  add_test(NAME blob_to_c_compiles_as_c11
    COMMAND ${IMB_HOST_CC} -x c -std=c11 -Wall -Wextra -Wpedantic -Werror -I${IMB_TO_C_OUT}
            -c ${IMB_TO_C_OUT}/example_blob_embedded.cpp -o ${CMAKE_CURRENT_BINARY_DIR}/example_blob_embedded_c.o)
endif()

add_executable(test_blob_cli test_cli.cpp test_cli_infer_quantize.cpp)
add_dependencies(test_blob_cli imb)
target_compile_options(test_blob_cli PRIVATE ${IMBRT_WARNINGS})
target_compile_definitions(test_blob_cli PRIVATE IMB_EXECUTABLE="$<TARGET_FILE:imb>")
target_link_libraries(test_blob_cli PRIVATE blob_test_support GTest::gtest_main)
gtest_discover_tests(test_blob_cli)

# Plain ctest entries on the CLI itself (no GoogleTest in between).
add_test(NAME blob_cli_inspect_example COMMAND imb blob inspect ${IMB_BLOB_TEST_DATA}/example_actor_float.imb)
set_tests_properties(blob_cli_inspect_example PROPERTIES PASS_REGULAR_EXPRESSION "CRC 0x[0-9a-f]+ ok")
add_test(NAME blob_cli_infer_example
  COMMAND imb infer ${IMB_BLOB_TEST_DATA}/example_actor_fixed.imb --input ${IMB_BLOB_TEST_DATA}/example_states.csv)
set_tests_properties(blob_cli_infer_example PROPERTIES PASS_REGULAR_EXPRESSION "^action\n")
add_test(NAME blob_cli_quantize_refuses_fixed
  COMMAND imb blob quantize ${IMB_BLOB_TEST_DATA}/example_actor_fixed.imb ${IMB_BLOB_TEST_TMP}/refused.imb)
set_tests_properties(blob_cli_quantize_refuses_fixed PROPERTIES WILL_FAIL TRUE)
