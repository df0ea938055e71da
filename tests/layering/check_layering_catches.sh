#!/usr/bin/env bash
# scripts/check_layering.sh must fail on each wrong-direction include: plants
# one into a copy of the source tree per rule and expects exit 1 every time
# (and 0 on the untouched copy).
set -uo pipefail
repo=$(cd "$(dirname "$0")/../.." && pwd)
check="$repo/scripts/check_layering.sh"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fresh() {
  rm -rf "$tmp/tree" && mkdir -p "$tmp/tree"
  cp -r "$repo/core" "$repo/hal" "$repo/sim" "$repo/targets" "$tmp/tree/"
}
fresh
bash "$check" "$tmp/tree" > /dev/null || { echo "FAIL: the untouched tree is refused"; exit 1; }
failures=0
while IFS='|' read -r file include; do
  fresh
  printf '#include "%s"\n' "$include" >> "$tmp/tree/$file"
  if bash "$check" "$tmp/tree" > /dev/null; then
    echo "FAIL: $file including $include was not caught"
    failures=$((failures + 1))
  fi
done <<'CASES'
core/control/control_step.hpp|tools/blob/host_blob.hpp
core/control/control_step.hpp|core/plants/cartpole/profile.hpp
core/blob/format.hpp|hal/clock.hpp
core/base/tick.hpp|core/control/sample.hpp
core/nn/mlp.hpp|sim/cartpole.hpp
hal/clock.hpp|targets/run_cycle.hpp
sim/cartpole.hpp|tools/train/mlp.hpp
targets/run_cycle.hpp|tools/blob/host_blob.hpp
targets/mps2/semihosting.hpp|tools/common/toml_file.hpp
CASES
[ $failures -eq 0 ] && echo "layering checks: every planted violation caught"
exit $(( failures > 0 ))
