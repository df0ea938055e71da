# imbrt_add_mps2_firmware(name sources...): a bare-metal image for QEMU's mps2
# boards (Cortex-M4F mps2-an386 with share/imbrt/toolchains/arm-none-eabi-cortex-m4.cmake,
# Cortex-M3 mps2-an385 with ...-cortex-m3.cmake): the installed startup
# (vector table, .data/.bss, FPU enable, semihosting exit codes) and linker
# script, linked without a heap; `name.elf` runs under the toolchain's
# CMAKE_CROSSCOMPILING_EMULATOR (QEMU), which also makes it a ctest test.
#
# imbrt_bytes_to_c(file name out.cpp): any file as
# `alignas(8) const unsigned char name[]` and `name_len` (e.g. a trained blob).
set(imbrt_MPS2_DIR "${imbrt_DATA_DIR}/mps2")
set(imbrt_BYTES_TO_C "${CMAKE_CURRENT_LIST_DIR}/bytes_to_c.cmake")

function(imbrt_add_mps2_firmware name)
  # The startup compiles on its own (the application's warning flags are not its).
  if(NOT TARGET imbrt_mps2_startup)
    add_library(imbrt_mps2_startup OBJECT "${imbrt_MPS2_DIR}/startup.cpp")
    target_link_libraries(imbrt_mps2_startup PRIVATE imbrt::core)
    target_compile_options(imbrt_mps2_startup PRIVATE -O2)
  endif()
  add_executable(${name} ${ARGN} $<TARGET_OBJECTS:imbrt_mps2_startup>)
  set_target_properties(${name} PROPERTIES SUFFIX ".elf")
  target_link_libraries(${name} PRIVATE imbrt::core)
  target_link_options(${name} PRIVATE "-T${imbrt_MPS2_DIR}/mps2.ld" "-Wl,-Map=${name}.map")
endfunction()

function(imbrt_bytes_to_c file name out)
  add_custom_command(OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -DIN=${file} -DOUT=${out} -DNAME=${name} -P ${imbrt_BYTES_TO_C}
    DEPENDS ${file} ${imbrt_BYTES_TO_C} VERBATIM)
endfunction()
