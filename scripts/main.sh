#!/usr/bin/env bash
# The main job, end to end on sensible defaults:
#   1. set up and build (host preset),
#   2. train IMB-DDPG on the paper's cart-pole (seed 10, 150 real episodes),
#   3. evaluate the best blob on the plant, float and quantised to fixed point,
#   4. run the fault-injection campaign on it (every scenario x every strategy),
#   5. embed the fixed-point blob as a C array for firmware.
# Everything lands in runs/main/ (override with IMB_OUT=DIR).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake --preset host >/dev/null
cmake --build --preset host
imb=build/host/bin/imb
out=${IMB_OUT:-runs/main}
episodes=${IMB_EPISODES:-150}
mkdir -p "$out"

step() { printf '\n== %s\n' "$*"; }

step "train: imb-ddpg, seed 10, $episodes real episodes -> $out/train"
"$imb" train --variant imb --seed 10 --episodes "$episodes" --out "$out/train"

step "evaluate the best blob on the plant (no exploration noise)"
"$imb" eval "$out/train/best.imb" --episodes 20

step "quantise to fixed point (int16, Q-formats from calibration) and evaluate"
"$imb" blob quantize "$out/train/best.imb" "$out/best_fixed.imb"
"$imb" eval "$out/best_fixed.imb" --episodes 20

step "fault-injection campaign (sensor loss, blackouts, stuck, NaN, packet loss, ...)"
"$imb" campaign --blob "$out/train/best.imb" --episodes 20 --out "$out/campaign"

step "deployable artefacts"
"$imb" blob to-c "$out/best_fixed.imb" --name imbrt_policy --out "$out/imbrt_policy.c"
"$imb" blob inspect "$out/best_fixed.imb" | head -n 12
cat <<DONE

Done. Results in $out/:
  train/episodes.csv, train/summary.json   learning curve and summary
  train/best.imb, best_fixed.imb            float and fixed-point blobs (actor + VE + LQR fallback)
  campaign/campaign.md, campaign/*.png      fault campaign table and the bridged-blackout plot
  imbrt_policy.c/.h                         the fixed-point blob as a const array for firmware
DONE
