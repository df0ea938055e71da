#!/usr/bin/env bash
# The main job, end to end on sensible defaults:
#   1. set up and build (host preset),
#   2. train the default variant (ddpg-gated: DDPG whose plant only ever runs
#      an actor validated in the virtual environment) on the paper's cart-pole
#      (seed 10, 150 real episodes); `imb train` tests best.imb and final.imb
#      on the plant (100 noise-free episodes) and keeps the one that passed as
#      deployed.imb, or exits non-zero when none did,
#   3. evaluate the deployed blob on the plant, float and quantised to fixed point,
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
variant=${IMB_VARIANT:-ddpg-gated}
mkdir -p "$out"

step() { printf '\n== %s\n' "$*"; }

step "train: $variant, seed 10, $episodes real episodes -> $out/train"
if ! "$imb" train --variant "$variant" --seed 10 --episodes "$episodes" --out "$out/train" --require-pass; then
  cat >&2 <<FAILED

FAILED: training finished, but no exported blob balanced every one of the
100 noise-free test episodes (numbers above and in $out/train/summary.json),
so nothing is deployed. Try: more real episodes (IMB_EPISODES=300), the
paper's variant with the gate (IMB_VARIANT=imb-gated), or another seed
(imb train --seed 20 ...). Nothing below this step ran.
FAILED
  exit 1
fi

step "evaluate the deployed blob on the plant (no exploration noise)"
"$imb" eval "$out/train/deployed.imb" --episodes 20

step "quantise to fixed point (int16, Q-formats from calibration) and evaluate"
"$imb" blob quantize "$out/train/deployed.imb" "$out/deployed_fixed.imb"
"$imb" eval "$out/deployed_fixed.imb" --episodes 20

step "fault-injection campaign (sensor loss, blackouts, stuck, NaN, packet loss, ...)"
"$imb" campaign --blob "$out/train/deployed.imb" --episodes 20 --out "$out/campaign"
# A controller that does not survive the fault-free case is no result to hand over.
nominal=$(awk -F, '$1 == "nominal" && $2 == "ve-bridging" { print $5 }' "$out/campaign/campaign.csv")
if ! awk -v s="${nominal:-0}" 'BEGIN { exit !(s >= 0.95) }'; then
  echo "FAILED: the deployed controller survived only ${nominal:-?} of the fault-free campaign episodes" \
       "($out/campaign/campaign.md); nothing is handed over." >&2
  exit 1
fi

step "deployable artefacts"
"$imb" blob to-c "$out/deployed_fixed.imb" --name imbrt_policy --out "$out/imbrt_policy.c"
"$imb" blob inspect "$out/deployed_fixed.imb" | head -n 12
cat <<DONE

Done. Results in $out/:
  train/episodes.csv, train/summary.json   learning curve and summary
  train/deployed.imb, deployed_fixed.imb    the tested float blob and its fixed-point twin (actor + VE + LQR fallback)
  campaign/campaign.md, campaign/*.png      fault campaign table and the bridged-blackout plot
  imbrt_policy.c/.h                         the fixed-point blob as a const array for firmware
DONE
