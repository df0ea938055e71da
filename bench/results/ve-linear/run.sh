#!/usr/bin/env bash
# The trained VE against the plant's linearisation written as a VE
# (`imb ve linearise`, issue 22): open-loop k-step errors on rollouts of the
# trained actor, then the campaign (default scenario set + blackout-from-rest
# sweep), float and Fixed16, for the cart-pole blob; k-step errors for the
# pendulum blob near upright.
# Usage (repository root, imb built in build/host): bash bench/results/ve-linear/run.sh [IMB]
set -euo pipefail
IMB=${1:-build/host/bin/imb}
OUT=bench/results/ve-linear
WORK=${VE_LINEAR_WORK:-/tmp/ve-linear-bench}
mkdir -p "$WORK"
run() { echo "\$ $*" | sed "s|$WORK|WORK|g"; nice -n 10 "$@"; }
CP=tests/data/trained_cartpole.imb
PE=tests/data/trained_pendulum.imb
{
  run "$IMB" ve linearise "$CP" --out "$OUT/linear_cartpole.imb"
  run "$IMB" blob quantize "$CP" "$WORK/trained_cartpole_fixed16.imb"
  run "$IMB" blob quantize "$OUT/linear_cartpole.imb" "$OUT/linear_cartpole_fixed16.imb"
  run "$IMB" ve linearise "$PE" --out "$WORK/linear_pendulum.imb"
} > "$OUT/blobs.txt" 2>&1

# k-step errors: held-out rows of a log of the trained actor exploring (OU noise σ 0.2 over 25 steps,
# no sensor noise, no dropped samples, so every error is the predictor's); `imb ve fit --compare` is
# the evaluator (the one-Adam-step fit it runs is discarded).
kstep() {  # log base blob...
  local log=$1 base=$2; shift 2
  for c in "$@"; do
    run "$IMB" ve fit "$log" "$WORK/unused.imb" --base "$base" --members 1 --steps 1 --horizon 1 25 50 100 \
      --compare "$c" | sed -n "/$(basename "$c")'s VE on the same rows/,/k-step windows/p"
  done
}
{
  run "$IMB" ve log "$CP" "$WORK/cartpole_log.csv" --rows 20000 --action-noise 0.2 --noise-steps 25 \
    --sensor-noise 0 --drop 0 --seed 2
  kstep "$WORK/cartpole_log.csv" "$CP" "$CP" "$OUT/linear_cartpole.imb" "$WORK/trained_cartpole_fixed16.imb" \
    "$OUT/linear_cartpole_fixed16.imb"
  # The pendulum swings up from anywhere; the linearisation is only meant near upright: the log's
  # rows with cos θ ≥ cos 0.5 (|θ| ≤ 0.5 rad, the survival band) in runs of contiguous rows.
  run "$IMB" ve log "$PE" "$WORK/pendulum_log.csv" --rows 60000 --action-noise 0.2 --noise-steps 25 \
    --sensor-noise 0 --drop 0 --seed 2
  awk -F, 'NR == 1 || ($1 >= 0.8775826 && $5 >= 0.8775826)' "$WORK/pendulum_log.csv" > "$WORK/pendulum_upright.csv"
  echo "pendulum log rows near upright: $(($(wc -l < "$WORK/pendulum_upright.csv") - 1))"
  kstep "$WORK/pendulum_upright.csv" "$PE" "$PE" "$WORK/linear_pendulum.imb"
} > "$OUT/kstep.txt" 2>&1

campaign() {  # name blob
  local name=$1 blob=$2
  echo "\$ imb campaign --blob $blob --episodes 100 --steps 2000 --seed 1 --out $name" >> "$OUT/campaign-commands.txt"
  nice -n 10 "$IMB" campaign --blob "$blob" --episodes 100 --steps 2000 --seed 1 --out "$WORK/$name" > /dev/null
  cp "$WORK/$name/campaign.csv" "$OUT/campaign-$name.csv"
  cp "$WORK/$name/sweep.csv" "$OUT/sweep-$name.csv"
}
: > "$OUT/campaign-commands.txt"
campaign trained-float "$CP"
campaign linear-float "$OUT/linear_cartpole.imb"
campaign trained-fixed16 "$WORK/trained_cartpole_fixed16.imb"
campaign linear-fixed16 "$OUT/linear_cartpole_fixed16.imb"
python3 "$OUT/tables.py" "$OUT"
(cd "$OUT" && gnuplot survival.gp)
# The rule: the better of the two predictors at each blob's bridging horizon, float and as Fixed16.
{
  for b in "$CP" "$PE"; do
    run "$IMB" ve choose "$b" --out "$WORK/chosen.imb"
    run "$IMB" ve choose "$b" --out "$WORK/chosen_fixed16.imb" --fixed16
  done
} > "$OUT/choose.txt" 2>&1
