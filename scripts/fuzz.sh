#!/usr/bin/env bash
# Builds the libFuzzer targets (preset `fuzz`: clang, build/fuzz) and runs
# each in turn; exits non-zero on the first crash, leak, UB, timeout or broken
# invariant (the reproducer is left in <build>/fuzz_artifacts/).
#   scripts/fuzz.sh [TARGET…]        120 s per target (FUZZ_SECONDS to change)
#   scripts/fuzz.sh --ci [TARGET…]   short CI run: 10 s per target, 20 s for the
#                                    blob reader (FUZZ_CI_SECONDS to change)
# TARGET is a name without the fuzz_ prefix (blob_reader, link_decoder, …);
# default: all of them. FUZZ_BUILD_DIR overrides the build directory.
set -euo pipefail
cd "$(dirname "$0")/.."

targets_all=(blob_reader link_decoder control_step csv_reader scenario runtime_overrides train_config
  deploy_receiver run_folder onnx_import)

ci=0
if [ "${1:-}" = "--ci" ]; then
  ci=1
  shift
fi
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=("${targets_all[@]}")

seconds_for() {
  if [ $ci = 0 ]; then
    echo "${FUZZ_SECONDS:-120}"
  elif [ "$1" = blob_reader ]; then
    echo "${FUZZ_CI_SECONDS:-20}"
  else
    echo "${FUZZ_CI_SECONDS:-10}"
  fi
}

# Seeds: inputs the parsers accept, so mutations start from valid structure
# (tests/fuzz/seeds/: nesting just under the TOML limit, for every form, and
# JSON nested thousands deep, which nlohmann parses and frees without recursion).
seed_files() {
  case "$1" in
    blob_reader) echo "$build"/fuzz_seeds/blob/*.imb tests/data/*.imb ;;
    csv_reader) echo tests/data/*.csv ;;
    onnx_import) echo tests/data/*.onnx ;;
    scenario | runtime_overrides) echo targets/fault_host/scenarios/*.toml tests/fuzz/seeds/toml/* ;;
    train_config) echo $(ls bench/results/training/*/*/config.toml 2>/dev/null | head -n 3) tests/fuzz/seeds/toml/* ;;
    run_folder)  # one finished run's episodes.csv and summary.json
      local run
      run=$(ls -d bench/results/training/*/*/ 2>/dev/null | head -n 1)
      echo "${run}summary.json" "${run}episodes.csv" tests/fuzz/seeds/run_folder/* ;;
    *) ;;
  esac
}

# Per-target libFuzzer options: the TOML targets get the structure dictionary
# and inputs long enough to nest hundreds of levels (they run on a small stack,
# tests/fuzz/fuzz_temp_file.hpp, so recursion per level crashes there).
options_for() {
  case "$1" in
    scenario | runtime_overrides | train_config) echo -dict=tests/fuzz/toml.dict -max_len=16384 ;;
    run_folder) echo -dict=tests/fuzz/run_folder.dict -max_len=65536 ;;
    *) ;;
  esac
}

build=${FUZZ_BUILD_DIR:-build/fuzz}
cmake --preset fuzz -B "$build" >/dev/null
cmake --build "$build" --target "${targets[@]/#/fuzz_}"

artifacts=$build/fuzz_artifacts/
scratch=$build/fuzz_scratch   # the file-based parsers' per-process input file
mkdir -p "$artifacts" "$scratch"
for t in "${targets[@]}"; do
  corpus=$build/fuzz_corpus/$t   # grows across runs
  mkdir -p "$corpus"
  for f in $(seed_files "$t"); do
    [ -e "$f" ] && cp -n "$f" "$corpus/$(echo "$f" | tr / _)"  # one name per source: three config.toml
  done
  s=$(seconds_for "$t")
  echo "fuzz: running fuzz_$t for ${s} s"
  # shellcheck disable=SC2046  # options_for's words are separate options
  TMPDIR=$scratch "$build/bin/fuzz_$t" -max_total_time="$s" -timeout=10 -rss_limit_mb=2048 $(options_for "$t") \
    -artifact_prefix="$artifacts" -print_final_stats=1 "$corpus"
done
echo "fuzz: no crash in ${targets[*]}"
