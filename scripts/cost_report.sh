#!/usr/bin/env bash
# The embedded cost from one command: builds the host imb (it makes the
# blobs) and the fw_cost images for Cortex-M4F and Cortex-M3, then writes
# bench/results/embedded-cost.{md,csv}: flash and RAM by section with the
# weights apart, static worst-case stack checked against painting under QEMU,
# and instructions per control step in every mode (-icount).
#   scripts/cost_report.sh [PATH_TO_HOST_IMB]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
imb=${1:-}
if [ -z "$imb" ]; then
  (cd "$root" && cmake --preset host >/dev/null)
  cmake --build "$root/build/host" -j2 --target imb
  imb="$root/build/host/bin/imb"
fi
for cpu in m4 m3; do
  cmake -S "$root" -B "$root/build/$cpu" -G Ninja \
    -DCMAKE_TOOLCHAIN_FILE="$root/toolchains/arm-none-eabi-cortex-$cpu.cmake" \
    -DEigen3_DIR=/usr/share/eigen3/cmake -DIMBRT_HOST_IMB="$imb" >/dev/null
  cmake --build "$root/build/$cpu" -j2 --target fw_cost_float fw_cost_fixed >/dev/null
done
python3 "$root/scripts/cost_report.py" "$root"
