#!/usr/bin/env bash
# Cross-builds the host-in-the-loop firmware (fw_link_loop) for one MCU.
#   scripts/hil_firmware.sh m4|m3 BUILD_DIR HOST_IMB [PUBLIC_KEY [release|development [PLANT]]]
# PUBLIC_KEY: a public key file of `imb key new`, built into the firmware to
# verify signed deploys (cmake/deploy_key.cmake); with it the firmware is a
# release build (refuses unsigned blobs) unless `development` is given.
# Without it: a development firmware with no key (docs/security.md).
# PLANT: the plant the firmware controls (IMBRT_FIRMWARE_PLANT, a folder under
# core/plants/; its built-in blob tests/data/trained_PLANT.imb); default: the
# build folder's, else the firmware CMake's default. One folder a plant.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cpu=$1 build=$2 imb=$3 key=${4:-} kind=${5:-release} plant=${6:-}
case "$cpu" in m4 | m3) ;; *) echo "hil_firmware: cpu must be m4 or m3, not '$cpu'" >&2; exit 2 ;; esac
case "$kind" in release) development=OFF ;; development) development=ON ;;
  *) echo "hil_firmware: the firmware kind must be release or development, not '$kind'" >&2; exit 2 ;; esac
if [ -n "$key" ] && [ ! -f "$key" ]; then echo "hil_firmware: $key: no such public key file" >&2; exit 1; fi
plant_flag=()
if [ -n "$plant" ]; then
  [ -f "$root/core/plants/$plant/profile.hpp" ] || { echo "hil_firmware: no plant '$plant' (core/plants/$plant/profile.hpp)" >&2; exit 2; }
  plant_flag=(-DIMBRT_FIRMWARE_PLANT="$plant")
fi
cmake -S "$root" -B "$build" -G Ninja \
  -DCMAKE_TOOLCHAIN_FILE="$root/toolchains/arm-none-eabi-cortex-$cpu.cmake" \
  -DEigen3_DIR=/usr/share/eigen3/cmake -DIMBRT_HOST_IMB="$imb" \
  -DIMBRT_DEPLOY_PUBLIC_KEY="$key" -DIMBRT_DEPLOY_DEVELOPMENT="$development" "${plant_flag[@]}" >/dev/null
cmake --build "$build" --target fw_link_loop
