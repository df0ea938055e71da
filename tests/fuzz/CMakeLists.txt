# libFuzzer targets (configure with the `fuzz` preset: clang++, -DIMBRT_FUZZ=ON).
# fuzz_blob_reader feeds arbitrary bytes to parse_blob and, when they parse,
# to load_network / load_networks and a forward pass of the cart-pole models.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "IMBRT_FUZZ needs clang++ (libFuzzer): use the `fuzz` preset")
endif()

set(IMBRT_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)

add_executable(fuzz_blob_reader fuzz_blob_reader.cpp)
target_compile_options(fuzz_blob_reader PRIVATE ${IMBRT_WARNINGS} ${IMBRT_FUZZ_FLAGS})
target_link_options(fuzz_blob_reader PRIVATE ${IMBRT_FUZZ_FLAGS})
target_link_libraries(fuzz_blob_reader PRIVATE imbrt_core)

# Seed corpus: valid float and fixed blobs (cart-pole and small shapes),
# written at build time by the tests' blob builder.
add_executable(make_fuzz_seeds make_fuzz_seeds.cpp ${PROJECT_SOURCE_DIR}/tests/core/test_blob_builder.cpp)
target_link_libraries(make_fuzz_seeds PRIVATE imbrt_core)
set(IMBRT_FUZZ_SEEDS ${CMAKE_BINARY_DIR}/fuzz_seeds/blob)
add_custom_command(
  OUTPUT ${IMBRT_FUZZ_SEEDS}/cartpole_float.imb
  COMMAND ${CMAKE_COMMAND} -E make_directory ${IMBRT_FUZZ_SEEDS}
  COMMAND make_fuzz_seeds ${IMBRT_FUZZ_SEEDS}
  DEPENDS make_fuzz_seeds
  COMMENT "Writing fuzz seed blobs")
add_custom_target(fuzz_seeds DEPENDS ${IMBRT_FUZZ_SEEDS}/cartpole_float.imb)
add_dependencies(fuzz_blob_reader fuzz_seeds)
