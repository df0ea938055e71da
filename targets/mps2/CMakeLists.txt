# Firmware images for QEMU's mps2 boards, built only in a cross build:
#   cmake -S . -B build/m4 -G Ninja -DCMAKE_TOOLCHAIN_FILE=toolchains/arm-none-eabi-cortex-m4.cmake
# Each image is also a ctest test run under QEMU (CMAKE_CROSSCOMPILING_EMULATOR).
add_library(mps2_startup OBJECT startup.cpp)
target_link_libraries(mps2_startup PUBLIC imbrt_core)

function(imbrt_firmware name)
  add_executable(${name} ${ARGN} $<TARGET_OBJECTS:mps2_startup>)
  set_target_properties(${name} PROPERTIES SUFFIX ".elf")
  target_link_libraries(${name} PRIVATE imbrt_core)
  target_compile_options(${name} PRIVATE -O2 ${IMBRT_WARNINGS})
  target_link_options(${name} PRIVATE -T${CMAKE_CURRENT_SOURCE_DIR}/mps2.ld -Wl,-Map=${name}.map)
  add_custom_command(TARGET ${name} POST_BUILD COMMAND arm-none-eabi-size $<TARGET_FILE:${name}>)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES TIMEOUT 120)
endfunction()

imbrt_firmware(fw_smoke smoke.cpp)
foreach(fw fw_core_selftest)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${fw}.cpp)
    imbrt_firmware(${fw} ${fw}.cpp)
  endif()
endforeach()
