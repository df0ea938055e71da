#!/usr/bin/env bash
# The fitted VE against the VE trained in the loop (issue 25): the log, the
# fit, the held-out k-step errors of both VEs, and the same campaign for both.
# Usage (from the repository root, after building imb in build/host):
#   bash bench/results/ve-fit/run.sh [IMB] [OLD_IMB]
# OLD_IMB (optional): an imb of the fit before this change, for the "before" row.
set -euo pipefail
IMB=${1:-build/host/bin/imb}
OLD=${2:-}
OUT=bench/results/ve-fit
WORK=${VE_FIT_WORK:-/tmp/ve-fit-bench}
BASE=tests/data/trained_cartpole.imb
S=targets/fault_host/scenarios
mkdir -p "$WORK"
printf 'residual_abs = [0.02, 0.08, 0.02, 0.08]\n' > "$WORK/default_residual.toml"
run() { echo "\$ $*" | sed "s|$WORK|WORK|g"; nice -n 10 "$@"; }
{
  # The log: the deployed actor explores (OU noise σ 0.2, 25 steps), sensor noise 1e-4, 2 % dropped.
  run "$IMB" ve log "$BASE" "$WORK/actor_log.csv" --rows 20000 --action-noise 0.2 --noise-steps 25 \
    --sensor-noise 1e-4 --drop 0.02 --seed 1
  run "$IMB" ve fit "$WORK/actor_log.csv" "$OUT/fitted.imb" --base "$BASE" --compare "$BASE" --horizon 1 10 25 50 100
  # Before: the log of docs/onnx.md's quick check (the LQR with white noise σ 0.3), the same fit.
  run "$IMB" ve log "$BASE" "$WORK/lqr_log.csv" --policy fallback --rows 20000 --action-noise 0.3 --noise-steps 0 \
    --sensor-noise 1e-4 --drop 0.02 --seed 1
  run "$IMB" ve fit "$WORK/lqr_log.csv" "$WORK/fitted_lqr_log.imb" --base "$BASE" --compare "$BASE" --horizon 1 10 25 50 100
  if [ -n "$OLD" ]; then
    run "$OLD" ve fit "$WORK/lqr_log.csv" "$WORK/old_fit_lqr_log.imb" --base "$BASE" --horizon 50
    run "$OLD" ve fit "$WORK/actor_log.csv" "$WORK/old_fit_actor_log.imb" --base "$BASE" --horizon 50
  fi
} > "$OUT/fit.txt" 2>&1
campaign() {  # name blob [extra args]
  local name=$1 blob=$2; shift 2
  echo "\$ imb campaign --blob $blob --episodes 100 --strategy ve-bridging --out $name $*" >> "$OUT/campaign-commands.txt"
  nice -n 10 "$IMB" campaign --blob "$blob" --episodes 100 --strategy ve-bridging --out "$WORK/$name" "$@" > /dev/null
  cp "$WORK/$name/campaign.csv" "$OUT/campaign-$name.csv"
  cp "$WORK/$name/sweep.csv" "$OUT/sweep-$name.csv"
}
: > "$OUT/campaign-commands.txt"
campaign in-loop "$BASE"
campaign fitted "$OUT/fitted.imb"
campaign fitted-default-residual "$OUT/fitted.imb" --runtime "$WORK/default_residual.toml"
campaign fitted-lqr-log "$WORK/fitted_lqr_log.imb"
if [ -n "$OLD" ]; then
  campaign old-fit-lqr-log "$WORK/old_fit_lqr_log.imb"
  campaign old-fit-actor-log "$WORK/old_fit_actor_log.imb"
fi
# k = 100 needs windows without dropped samples: an independent log, imb ve fit --compare as the evaluator.
{
  run "$IMB" ve log "$BASE" "$WORK/eval_log.csv" --rows 20000 --action-noise 0.2 --noise-steps 25 --sensor-noise 1e-4 \
    --drop 0 --seed 2
  for c in "$OUT/fitted.imb" "$BASE"; do
    run "$IMB" ve fit "$WORK/eval_log.csv" "$WORK/unused.imb" --base "$BASE" --members 1 --steps 1 \
      --horizon 25 50 100 --compare "$c" | sed -n "/$(basename "$c")'s VE on the same rows/,/k-step windows/p"
  done
} > "$OUT/eval-k100.txt" 2>&1
python3 "$OUT/compare.py" "$OUT"
/usr/bin/python3 "$OUT/kstep.py" "$WORK/actor_log.csv" "$OUT"
