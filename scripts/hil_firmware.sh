#!/usr/bin/env bash
# Cross-builds the host-in-the-loop firmware (fw_link_loop) for one MCU.
#   scripts/hil_firmware.sh m4|m3 BUILD_DIR HOST_IMB
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cpu=$1 build=$2 imb=$3
case "$cpu" in m4 | m3) ;; *) echo "hil_firmware: cpu must be m4 or m3, not '$cpu'" >&2; exit 2 ;; esac
cmake -S "$root" -B "$build" -G Ninja \
  -DCMAKE_TOOLCHAIN_FILE="$root/toolchains/arm-none-eabi-cortex-$cpu.cmake" \
  -DEigen3_DIR=/usr/share/eigen3/cmake -DIMBRT_HOST_IMB="$imb" >/dev/null
cmake --build "$build" --target fw_link_loop
