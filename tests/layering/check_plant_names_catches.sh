#!/usr/bin/env bash
# scripts/check_plant_names.sh must pass on the tree, fail on a new generic
# file that names a plant (any spelling), and fail on a listed file that no
# longer names one (the ratchet), each on a copy of the tree.
set -uo pipefail
repo=$(cd "$(dirname "$0")/../.." && pwd)
check="$repo/scripts/check_plant_names.sh"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fresh() {
  rm -rf "$tmp/tree" && mkdir -p "$tmp/tree/tests"
  cp -r "$repo/core" "$repo/hal" "$repo/sim" "$repo/tools" "$repo/targets" "$repo/scripts" "$tmp/tree/"
  cp "$repo/CMakeLists.txt" "$tmp/tree/"
  mkdir -p "$tmp/tree/bench" && cp -r "$repo/bench/control" "$repo/bench/core" "$repo/bench/pytorch" "$repo/bench/train" \
    "$repo/bench/CMakeLists.txt" "$tmp/tree/bench/"
  cp -r "$repo/tests/layering" "$tmp/tree/tests/"
}
fresh
bash "$check" "$tmp/tree" > /dev/null || { echo "FAIL: the untouched tree is refused"; bash "$check" "$tmp/tree"; exit 1; }
failures=0
for spelling in "cartpole" "Cart-Pole" "CARTPOLE" "pendulum" "cart_pole"; do
  fresh
  printf '// a generic helper for the %s\n' "$spelling" > "$tmp/tree/core/control/new_helper.hpp"
  if bash "$check" "$tmp/tree" > /dev/null; then
    echo "FAIL: a new generic file naming '$spelling' was not caught"
    failures=$((failures + 1))
  fi
done
fresh  # a listed file made generic, but left on the list
printf '// generic\n' > "$tmp/tree/core/nn/dense_fixed16.hpp"
if bash "$check" "$tmp/tree" > /dev/null; then
  echo "FAIL: a listed file that no longer names a plant was not caught"
  failures=$((failures + 1))
fi
fresh  # a plant's own files may name it
printf '// the pendulum\n' >> "$tmp/tree/core/plants/pendulum/profile.hpp"
printf '// the pendulum\n' >> "$tmp/tree/sim/pendulum.hpp"
bash "$check" "$tmp/tree" > /dev/null || { echo "FAIL: a plant's own files were refused"; failures=$((failures + 1)); }
[ $failures -eq 0 ] && echo "plant-name checks: every planted name caught"
exit $(( failures > 0 ))
