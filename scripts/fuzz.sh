#!/usr/bin/env bash
# Builds the libFuzzer target for the blob reader/loader (preset `fuzz`,
# clang, build/fuzz) and runs it; exits non-zero on any crash, leak or UB.
#   scripts/fuzz.sh          5 minutes (FUZZ_SECONDS to change)
#   scripts/fuzz.sh --ci     short run for CI: 30 s or 100,000 executions
set -euo pipefail
cd "$(dirname "$0")/.."

if [ "${1:-}" = "--ci" ]; then
  limits=(-max_total_time=30 -runs=100000)
else
  limits=(-max_total_time="${FUZZ_SECONDS:-300}")
fi

cmake --preset fuzz >/dev/null
cmake --build --preset fuzz --target fuzz_blob_reader

build=build/fuzz
corpus=$build/fuzz_corpus/blob     # grows across runs; seeds are added below
artifacts=$build/fuzz_artifacts/
mkdir -p "$corpus" "$artifacts"
cp -n "$build"/fuzz_seeds/blob/*.imb "$corpus"/
# Valid blobs produced by the host tools, when present, are good seeds too.
for f in tests/data/*.imb; do
  [ -e "$f" ] && cp -n "$f" "$corpus"/
done

echo "fuzz: running fuzz_blob_reader ${limits[*]}"
"$build"/bin/fuzz_blob_reader "${limits[@]}" -artifact_prefix="$artifacts" -print_final_stats=1 "$corpus"
echo "fuzz: no crash"
