#!/usr/bin/env bash
# The main job, end to end on sensible defaults:
#   1. set up and build (host preset),
#   2. train the default variant (ddpg-gated: DDPG whose plant only ever runs
#      an actor validated in the virtual environment) on the paper's cart-pole
#      (seed 10, 150 real episodes); `imb train` tests best.imb and final.imb
#      on the plant (100 noise-free episodes) and keeps the one that passed as
#      deployed.imb, or exits non-zero when none did,
#   3. evaluate the deployed blob on the plant, float and quantised to fixed point,
#   4. run the in-process fault-injection campaign on it (every scenario x every strategy),
#   5. build the firmware with the blob (Cortex-M4F by default) and run it host-in-the-loop
#      under QEMU (`imb hil`): the plant here, 10 % frame loss both ways and a 0.5 s sensor
#      blackout every 4 s (targets/fault_host/scenarios/hil_default.toml), plus the fault-free case,
#   6. embed the fixed-point blob as a C array for firmware.
# It fails (exit 1, a plain message) when training produced no blob that passed, or when the
# fault-free survival, in-process or host-in-the-loop, is below 95 %.
# Options (environment variables):
#   IMB_OUT=DIR            results (default runs/main)
#   IMB_BLOB=FILE          your own float blob: skips training (step 2)
#   IMB_EPISODES=N         real training episodes (default 150); IMB_VARIANT=NAME (default ddpg-gated)
#   IMB_TARGET=BOARD       mps2-an386 (Cortex-M4F, float; default) or mps2-an385 (Cortex-M3, Fixed16)
#   IMB_SCENARIO=FILE      the host-in-the-loop fault scenario (default hil_default.toml)
#   IMB_HIL_EPISODES=N     host-in-the-loop episodes per scenario (default 5; 2000 steps each)
#   IMB_CAMPAIGN=0         skip the in-process campaign (step 4)
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/phase_timing.sh
phase "setup and build (host preset)"
bash scripts/setup.sh
cmake --preset host >/dev/null
cmake --build --preset host
imb=build/host/bin/imb
out=${IMB_OUT:-runs/main}
episodes=${IMB_EPISODES:-150}
variant=${IMB_VARIANT:-ddpg-gated}
target=${IMB_TARGET:-mps2-an386}
scenario=${IMB_SCENARIO:-targets/fault_host/scenarios/hil_default.toml}
hil_episodes=${IMB_HIL_EPISODES:-5}
mkdir -p "$out"

step() { phase "$@"; }
# survival_of CSV SCENARIO: its ve-bridging survival; at_least FRACTION VALUE: VALUE >= FRACTION.
survival_of() { awk -F, -v s="$2" '$1 == s && $2 == "ve-bridging" { print $5 }' "$1"; }
at_least() { awk -v s="${2:-0}" -v t="$1" 'BEGIN { exit !(s >= t) }'; }

if [ -n "${IMB_BLOB:-}" ]; then
  step "your blob $IMB_BLOB (IMB_BLOB set: no training)"
  mkdir -p "$out/train"
  cp "$IMB_BLOB" "$out/train/deployed.imb"
else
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
fi

step "evaluate the deployed blob on the plant (no exploration noise)"
"$imb" eval "$out/train/deployed.imb" --episodes 20

step "quantise to fixed point (int16, Q-formats from calibration) and evaluate"
"$imb" blob quantize "$out/train/deployed.imb" "$out/deployed_fixed.imb"
"$imb" eval "$out/deployed_fixed.imb" --episodes 20

if [ "${IMB_CAMPAIGN:-1}" != 0 ]; then
  step "in-process fault-injection campaign (sensor loss, blackouts, stuck, NaN, packet loss, ...)"
  "$imb" campaign --blob "$out/train/deployed.imb" --episodes 20 --out "$out/campaign"
  # A controller that does not survive the fault-free case is no result to hand over.
  nominal=$(survival_of "$out/campaign/campaign.csv" nominal)
  if ! at_least 0.95 "$nominal"; then
    echo "FAILED: the deployed controller survived only ${nominal:-?} of the fault-free campaign episodes" \
         "($out/campaign/campaign.md); nothing is handed over." >&2
    exit 1
  fi
fi

step "firmware for $target with the blob, host-in-the-loop under QEMU: $hil_episodes episodes x 2000 steps, fault-free and $(basename "$scenario")"
echo "(the blob reaches the target embedded in the firmware at build time, one firmware build per blob in" \
     "build/hil-firmware/; imb deploy sends one over the link instead, but the target's slots do not survive a QEMU restart yet)"
"$imb" hil --target "$target" --blob "$out/train/deployed.imb" --scenario targets/fault_host/scenarios/nominal.toml \
  --scenario "$scenario" --episodes "$hil_episodes" --steps 2000 --out "$out/hil"
sed -n '/^## Survival/,/^Per-cell/p' "$out/hil/hil.md" | head -n -1
nominal=$(survival_of "$out/hil/campaign.csv" nominal)
if ! at_least 0.95 "$nominal"; then
  echo "FAILED: on $target the firmware kept the pole up in only ${nominal:-?} of the fault-free" \
       "host-in-the-loop episodes ($out/hil/hil.md); nothing is handed over." >&2
  exit 1
fi

step "deployable artefacts"
"$imb" blob to-c "$out/deployed_fixed.imb" --name imbrt_policy --out "$out/imbrt_policy.c"
"$imb" blob inspect "$out/deployed_fixed.imb" | head -n 12
phase_summary
cat <<DONE

Done. Results in $out/:
  train/episodes.csv, train/summary.json   learning curve and summary
  train/deployed.imb, deployed_fixed.imb    the tested float blob and its fixed-point twin (actor + VE + LQR fallback)
  campaign/campaign.md, campaign/*.png      in-process fault campaign table and the bridged-blackout plot
  hil/hil.md, hil/comparison.md, hil/*.png  host-in-the-loop survival on $target, vs in-process, the traced blackout
  imbrt_policy.c/.h                         the fixed-point blob as a const array for firmware
DONE
