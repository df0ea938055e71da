#!/usr/bin/env bash
# Cross-builds the core/ firmware images for Cortex-M4F (mps2-an386) and
# Cortex-M3 without FPU (mps2-an385) and runs each under QEMU through ctest.
#   scripts/embedded.sh [PATH_TO_HOST_IMB]
# The host imb (when given) turns blobs into C arrays for the firmware (imb blob to-c).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
imb=${1:-}
for cpu in m4 m3; do
  build="$root/build/$cpu"
  cmake -S "$root" -B "$build" -G Ninja \
    -DCMAKE_TOOLCHAIN_FILE="$root/toolchains/arm-none-eabi-cortex-$cpu.cmake" \
    -DEigen3_DIR=/usr/share/eigen3/cmake -DIMBRT_HOST_IMB="$imb" >/dev/null
  cmake --build "$build"
  ctest --test-dir "$build" --output-on-failure
done
