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
