# Cortex-M4F (single-precision FPU), bare metal, newlib-nano.
# QEMU machine mps2-an386: 4 MiB flash at 0x0, 4 MiB RAM at 0x20000000.
set(CMAKE_SYSTEM_PROCESSOR cortex-m4)
set(IMBRT_MCU_FLAGS "-mcpu=cortex-m4 -mfpu=fpv4-sp-d16 -mfloat-abi=hard -mthumb --specs=nano.specs")
set(IMBRT_QEMU_MACHINE mps2-an386)
set(IMBRT_QEMU_CPU cortex-m4)
include(${CMAKE_CURRENT_LIST_DIR}/arm-none-eabi-common.cmake)
