# Cortex-M3 without FPU: the target for the integer-only fixed-point path.
# QEMU machine mps2-an385 (same memory map as an386).
set(CMAKE_SYSTEM_PROCESSOR cortex-m3)
set(IMBRT_MCU_FLAGS "-mcpu=cortex-m3 -mfloat-abi=soft -mthumb --specs=nano.specs")
set(IMBRT_QEMU_MACHINE mps2-an385)
set(IMBRT_QEMU_CPU cortex-m3)
include(${CMAKE_CURRENT_LIST_DIR}/arm-none-eabi-common.cmake)
