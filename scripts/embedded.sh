#!/usr/bin/env bash
# Cross-builds the core/ firmware images for Cortex-M4F (mps2-an386) and
# Cortex-M3 without FPU (mps2-an385), runs each under QEMU through ctest and,
# given the host imb, checks that the firmware's actor outputs equal the
# host's: fixed point bit for bit, float within one micro-unit.
#   scripts/embedded.sh [PATH_TO_HOST_IMB]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
imb=${1:-}
probes="$root/tests/data/probe_states.csv"

# Host outputs in micro-units, one per line, for blob $1.
host_micro() {
  "$imb" infer "$1" --input "$probes" | tail -n +2 |
    awk '{ v = $1 * 1e6; printf "%d\n", (v < 0 ? v - 0.5 : v + 0.5) }'
}

for cpu in m4 m3; do
  build="$root/build/$cpu"
  cmake -S "$root" -B "$build" -G Ninja \
    -DCMAKE_TOOLCHAIN_FILE="$root/toolchains/arm-none-eabi-cortex-$cpu.cmake" \
    -DEigen3_DIR=/usr/share/eigen3/cmake -DIMBRT_HOST_IMB="$imb" >/dev/null
  cmake --build "$build"
  ctest --test-dir "$build" --output-on-failure

  [ -n "$imb" ] || continue
  for kind in float fixed; do
    firmware=$(ctest --test-dir "$build" -R fw_core_selftest -V | sed -n "s/^[0-9]*: $kind,[0-9]*,//p")
    host=$(host_micro "$root/tests/data/example_actor_$kind.imb")
    tolerance=$([ "$kind" = fixed ] && echo 0 || echo 1)
    if ! paste <(echo "$firmware") <(echo "$host") |
        awk -v tol="$tolerance" 'NF != 2 || ($1 - $2 > tol || $2 - $1 > tol) { bad = 1; print "  mismatch: firmware " $1 " host " $2 }
                                 END { exit bad || NR == 0 }'; then
      echo "embedded: $cpu $kind actor outputs differ from the host's"; exit 1
    fi
    echo "embedded: $cpu $kind actor outputs match the host's ($(echo "$firmware" | wc -l) probes, tolerance $tolerance µ)"
  done
done
