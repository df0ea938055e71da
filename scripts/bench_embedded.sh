#!/usr/bin/env bash
# Instructions per forward pass on Cortex-M4F and Cortex-M3 (QEMU -icount),
# written to bench/results/embedded-inference.{md,csv}.
#   scripts/bench_embedded.sh PATH_TO_HOST_IMB
# -icount shift=8: one instruction = 2^8 ns of virtual time; SysTick ticks at
# 25 MHz (40 ns), so instructions = ticks * 40 / 2^shift. Exact and repeatable.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
imb=${1:?usage: scripts/bench_embedded.sh PATH_TO_HOST_IMB}
out="$root/bench/results"
mkdir -p "$out"
csv="$out/embedded-inference.csv"
shift=8  # one instruction = 256 ns of virtual time: M3 soft-float steps (~0.7M instructions) fit SysTick's 24 bits
echo "cpu,network,number_type,instructions_per_forward,macs,instructions_per_mac" > "$csv"

bash "$root/scripts/embedded.sh" "$imb" >/dev/null || { echo "bench_embedded: scripts/embedded.sh failed" >&2; exit 1; }
for cpu in m4 m3; do
  machine=$([ $cpu = m4 ] && echo mps2-an386 || echo mps2-an385)
  core=$([ $cpu = m4 ] && echo cortex-m4 || echo cortex-m3)
  qemu-system-arm -M $machine -cpu $core -icount shift=$shift -display none -monitor none -serial none \
    -chardev stdio,id=semi -semihosting-config enable=on,target=native,chardev=semi \
    -kernel "$root/build/$cpu/bin/fw_bench_inference.elf" |
  awk -F, -v cpu=$core -v shift=$shift '
    $1 == "baseline" { base = $2 / $3; next }
    NF == 3 {
      split($1, p, "_"); macs = (p[1] == "actor") ? 4416 : 4672
      instr = ($2 / $3 - base) * 40 / 2^shift
      printf "%s,%s,%s,%.0f,%d,%.2f\n", cpu, p[1], p[2], instr, macs, instr / macs
    }' >> "$csv"
  # One whole control step while bridging (VE + checks + failsafe + actor + fallback + shaping).
  qemu-system-arm -M $machine -cpu $core -icount shift=$shift -display none -monitor none -serial none \
    -chardev stdio,id=semi -semihosting-config enable=on,target=native,chardev=semi \
    -kernel "$root/build/$cpu/bin/fw_control_loop.elf" |
  awk -v cpu=$core -v shift=$shift '
    /^control_(float|fixed):/ {
      kind = substr($1, 9, 5)
      for (i = 2; i <= NF; ++i) if ($i ~ /^step_ticks=/) { split($i, kv, "="); ticks = kv[2] }
      printf "%s,control_step,%s,%.0f,%d,%.2f\n", cpu, kind, ticks * 40 / 2^shift, 4416 + 4672 + 4, ticks * 40 / 2^shift / (4416 + 4672 + 4)
    }' >> "$csv"
done

commit=$(git -C "$root" rev-parse --short HEAD)
{
  echo "# Inference on the microcontroller: instructions per forward pass"
  echo
  echo "Command: \`scripts/bench_embedded.sh build/host/bin/imb\` (commit $commit); host CPU $(lscpu | sed -n 's/^Model name: *//p' | head -1)."
  echo "QEMU $(qemu-system-arm --version | head -1 | awk '{print $4}') with \`-icount shift=$shift\`, firmware \`targets/mps2/fw_bench_inference.cpp\` built -O2 with"
  echo "\`toolchains/arm-none-eabi-cortex-m4.cmake\` (mps2-an386, FPU) and \`-cortex-m3.cmake\` (mps2-an385, no FPU)."
  echo "These are **instructions, not cycles**: on silicon a float multiply-accumulate and a load cost more cycles than one"
  echo "instruction; counts are exact and repeatable. Networks: actor 4→64→64→1 (4,416 MACs), VE 5→64→64→4 (4,672 MACs)."
  echo "\`control_step\` is one whole step of \`core/control\` while bridging a blackout (\`targets/mps2/fw_control_loop.cpp\`, trained blob):"
  echo "VE + validation + failsafe + actor + LQR fallback + actuator shaping (9,092 MACs)."
  echo
  echo "\"before\": \`embedded-inference-before.csv\`, the same benchmark at commit a3be57d, before the kernels of"
  echo "\`core/nn/dense_f32_vfp.hpp\` (VLDM + VFMA, two rows a pass) and \`core/nn/dense_fixed16_dsp.hpp\` (LDM + SMLAD)."
  echo
  echo "| CPU | network | number type | instructions / forward | instructions / MAC | before: instructions / MAC |"
  echo "|---|---|---|---:|---:|---:|"
  awk -F, 'NR == FNR { if (FNR > 1) before[$1 "," $2 "," $3] = $6; next }
           FNR > 1 { b = before[$1 "," $2 "," $3]; printf "| %s | %s | %s | %s | %s | %s |\n", $1, $2, $3, $4, $6, (b == "" ? "–" : b) }' \
    "$out/embedded-inference-before.csv" "$csv"
} > "$out/embedded-inference.md"
cat "$out/embedded-inference.md"
