# Shared part of the bare-metal ARM toolchains. The including file sets
# IMBRT_MCU_FLAGS, IMBRT_QEMU_MACHINE and IMBRT_QEMU_CPU first.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

# --specs=nano.specs on compile lines too: newlib-nano changes struct _reent.
set(CMAKE_C_FLAGS_INIT "${IMBRT_MCU_FLAGS} -ffunction-sections -fdata-sections")
set(CMAKE_CXX_FLAGS_INIT "${IMBRT_MCU_FLAGS} -ffunction-sections -fdata-sections -fno-exceptions -fno-rtti -fno-threadsafe-statics -fno-use-cxa-atexit")
# Own startup code; no _sbrk is provided, so any heap use fails to link.
set(CMAKE_EXE_LINKER_FLAGS_INIT "-nostartfiles -Wl,--gc-sections")

# Semihosting on a chardev so ctest sees the output on stdout; exit codes propagate.
set(CMAKE_CROSSCOMPILING_EMULATOR
    qemu-system-arm;-M;${IMBRT_QEMU_MACHINE};-cpu;${IMBRT_QEMU_CPU};-display;none;-monitor;none;-serial;none;-chardev;stdio,id=semi;-semihosting-config;enable=on,target=native,chardev=semi;-kernel)

set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
