#!/usr/bin/env bash
# Installs the Debian packages imbrt needs, only when something is missing.
# Idempotent: safe to call from every entry point (main job, tests, CI).
set -euo pipefail

# Every program the tests and the main job run beyond a minimal Debian 12
# (debootstrap --variant=minbase); scripts/fresh-root-check.sh checks the list.
packages=(
  cmake ninja-build g++ git                                   # the build; git: provenance, tests
  libeigen3-dev libgtest-dev libbenchmark-dev
  libcli11-dev nlohmann-json3-dev libtomlplusplus-dev
  libsodium-dev curl xz-utils patch                           # signed deploys; the rest: scripts/fetch_libsodium.sh
  gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib
  qemu-system-arm                                             # firmware tests, imb deploy/hil
  g++-aarch64-linux-gnu qemu-user                             # test.sh --cross
  clang libclang-rt-14-dev                                    # the fuzzers (libFuzzer)
  gnuplot-nox                                                 # PNGs of campaign, hil, report
  python3                                                     # fw_cost_* ctests, tests/hil/hil_cli_test.sh
  libonnx-dev libprotobuf-dev                                 # imb blob import / export-onnx (ONNX protobuf classes)
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "setup: installing ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then
  SUDO=sudo
else
  SUDO=
fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
