#!/usr/bin/env bash
# Reruns the headline benchmarks into bench/results/headline/, one CSV per
# benchmark and preset (metric,value,unit,preset,commit,cpu,date), then
# regenerates the README's headline table from those files
# (scripts/bench_readme_table.py; tests/docs/test_readme_figures.cpp checks it).
#
#   scripts/bench.sh [PART...]    PART: inference control training embedded (default: all)
#
# Environment:
#   IMB_BENCH_PRESETS   presets of the host parts (default "host host-native")
#   IMB_RTNEURAL_DIR    a checkout of github.com/jatinchowdhury18/RTNeural outside
#                       this repository: inference is then compared with RTNeural
#                       itself, not only with the in-repository Eigen stand-in
#   IMB_BENCH_ROUNDS    rounds of the interleaved inference comparison (default 101)
# The embedded part needs arm-none-eabi-gcc and qemu-system-arm; without them
# it is skipped with a message. Benchmarks want a quiet machine: the figures
# of a loaded one are slower and noisier (each file records its load average).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
out=bench/results/headline
parts=("$@")
[ ${#parts[@]} -eq 0 ] && parts=(inference control training embedded)
for p in "${parts[@]}"; do
  case "$p" in
    inference | control | training | embedded) ;;
    *) echo "bench.sh: error: unknown part '$p' (inference, control, training, embedded)" >&2; exit 2 ;;
  esac
done
presets=${IMB_BENCH_PRESETS:-host host-native}
rounds=${IMB_BENCH_ROUNDS:-101}

commit=$(git rev-parse --short=7 HEAD)
git diff --quiet HEAD -- . ':!bench/results' ':!README.md' || commit="$commit-dirty"
# The CSV's separators out of the CPU's name.
cpu=$(lscpu | sed -n 's/^Model name:[[:space:]]*//p' | head -1 | tr ',;' '  ')
cpu="${cpu:-unknown} ($(nproc) CPUs)"
mkdir -p "$out"

# stdin: metric,value,unit (with a header); stdout: the same rows with provenance.
with_provenance() {
  local preset=$1 date
  date=$(date -u +%Y-%m-%dT%H:%M:%SZ)
  awk -F, -v OFS=, -v preset="$preset" -v commit="$commit" -v cpu="$cpu" -v date="$date" \
      -v load="$(cut -d' ' -f1 /proc/loadavg)" '
    NR == 1 { print "metric,value,unit,preset,commit,cpu,date"; next }
    { print $1, $2, $3, preset, commit, cpu, date }
    END { print "load_average_before", load, "runnable", preset, commit, cpu, date }'
}

# publish FILE PRESET FILTER COMMAND...: runs COMMAND, its output through
# FILTER (metric,value,unit), and writes FILE only if both succeeded (a failed
# benchmark leaves the old file).
publish() {
  local file=$1 preset=$2 filter=$3; shift 3
  local raw="$file.raw.tmp"
  if ! "$@" >"$raw" 2>/dev/null; then
    echo "bench.sh: error: $* failed; $file left as it was" >&2
    rm -f "$raw"
    exit 1
  fi
  $filter <"$raw" | with_provenance "$preset" >"$file.tmp"
  rm -f "$raw"
  mv "$file.tmp" "$file"
  echo "bench.sh: wrote $file"
}

build() {
  local preset=$1; shift
  local extra=()
  [ -n "${IMB_RTNEURAL_DIR:-}" ] && extra=(-DIMBRT_RTNEURAL_DIR="$IMB_RTNEURAL_DIR")
  cmake --preset "$preset" "${extra[@]}" >/dev/null
  cmake --build "build/$preset" --target "$@" >/dev/null
}

# Google Benchmark CSV on stdin -> metric,value,unit of the *_median rows:
# cpu_time as <name>.cpu_ns, and the counter column named $1 (if any).
gbench_medians() {
  awk -F, -v counter="${1:-}" '
    /^name,/ { for (i = 1; i <= NF; ++i) { gsub(/"/, "", $i); col[$i] = i }; print "metric,value,unit"; next }
    /_median"/ && ("cpu_time" in col) {
      name = $1; gsub(/"/, "", name); sub(/_median$/, "", name)
      print name ".cpu_" $col["time_unit"] "," $col["cpu_time"] "," $col["time_unit"]
      if (counter != "" && (counter in col) && $col[counter] != "") print name "." counter "," $col[counter] ",per_s"
    }'
}

gbench_step_rate() { gbench_medians steps_per_s; }

# embedded-cost.csv (cpu,number_type,metric,value,unit) -> the headline metrics.
embedded_headline() {
  awk -F, 'NR == 1 { print "metric,value,unit"; next }
    $3 ~ /^(step_instructions_max|step_instructions_per_mac|flash_excluding_weights_and_harness|ram_worst_case_excluding_harness)$/ {
      print $1 "." $2 "." $3 "," $4 "," $5 }'
}

for part in "${parts[@]}"; do
  case "$part" in
    inference)
      for preset in $presets; do
        build "$preset" bench_vs_rtneural
        publish "$out/inference-$preset.csv" "$preset" cat "build/$preset/bin/bench_vs_rtneural" "$rounds"
      done
      [ -n "${IMB_RTNEURAL_DIR:-}" ] || echo "bench.sh: inference against the Eigen stand-in only (set IMB_RTNEURAL_DIR for RTNeural itself)"
      ;;
    control)
      for preset in $presets; do
        build "$preset" bench_control_step
        publish "$out/control-step-$preset.csv" "$preset" gbench_medians \
          "build/$preset/bin/bench_control_step" --benchmark_repetitions=9 --benchmark_report_aggregates_only=true \
          --benchmark_format=csv
      done
      ;;
    training)
      for preset in $presets; do
        build "$preset" bench_train
        publish "$out/training-$preset.csv" "$preset" gbench_step_rate \
          "build/$preset/bin/bench_train" --benchmark_filter='BM_TrainStep/256/64$' --benchmark_repetitions=9 \
          --benchmark_report_aggregates_only=true --benchmark_min_time=0.3 --benchmark_format=csv
      done
      ;;
    embedded)
      if command -v arm-none-eabi-gcc >/dev/null && command -v qemu-system-arm >/dev/null; then
        bash scripts/cost_report.sh
        publish "$out/embedded.csv" cross-arm-none-eabi embedded_headline cat bench/results/embedded-cost.csv
      else
        echo "bench.sh: embedded part skipped: arm-none-eabi-gcc and qemu-system-arm are needed (scripts/setup.sh lists the packages)"
      fi
      ;;
  esac
done
python3 scripts/bench_readme_table.py "$root"
