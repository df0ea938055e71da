# Golden vectors (Fixed16 bit for bit on every architecture) and a closed-loop
# episode: built for the host and for aarch64 (toolchains/aarch64-linux-gnu.cmake,
# run through qemu-aarch64 as CMAKE_CROSSCOMPILING_EMULATOR).
foreach(name test_golden_vectors test_closed_loop)
  add_executable(${name} ${name}.cpp)
  target_compile_options(${name} PRIVATE ${IMBRT_WARNINGS})
  target_compile_definitions(${name} PRIVATE IMBRT_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
  target_link_libraries(${name} PRIVATE imbrt_core GTest::gtest_main)
  gtest_discover_tests(${name})
endforeach()
# Each plant's Fixed16 golden set (tests/data/golden_fixed16.cmake) as
# IMBRT_GOLDEN_BLOB_<plant> / IMBRT_GOLDEN_CSV_<plant>, the firmware's table.
include(${PROJECT_SOURCE_DIR}/tests/data/golden_fixed16.cmake)
get_cmake_property(golden_vars VARIABLES)
list(FILTER golden_vars INCLUDE REGEX "^imbrt_golden_fixed16_")
foreach(var IN LISTS golden_vars)
  string(REGEX REPLACE "^imbrt_golden_fixed16_" "" plant "${var}")
  list(GET ${var} 0 golden_blob)
  list(GET ${var} 1 golden_csv)
  target_compile_definitions(test_golden_vectors PRIVATE IMBRT_GOLDEN_BLOB_${plant}="${golden_blob}"
                             IMBRT_GOLDEN_CSV_${plant}="${golden_csv}")
endforeach()
if(CMAKE_CROSSCOMPILING)
  return()
endif()

# core/ cross-compiled for Cortex-M4F and Cortex-M3 and run under QEMU: proves
# that no host-only code crept into core/ and that firmware links without a heap.
find_program(ARM_GXX arm-none-eabi-g++)
find_program(QEMU_ARM qemu-system-arm)
if(ARM_GXX AND QEMU_ARM)
  set(imb_path "")
  if(TARGET imb)
    set(imb_path $<TARGET_FILE:imb>)
  endif()
  add_test(NAME embedded_firmware_under_qemu
           COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/embedded.sh ${imb_path})
  set_tests_properties(embedded_firmware_under_qemu PROPERTIES LABELS embedded TIMEOUT 600 RUN_SERIAL TRUE)
else()
  message(WARNING "arm-none-eabi-g++ or qemu-system-arm missing: embedded test not added (run scripts/setup.sh)")
endif()
