#!/usr/bin/env bash
# The main job, end to end on sensible defaults:
#   1. set up and build `imb` (host preset),
#   2. train the default variant (imb-gated-early: IMB-DDPG whose plant only ever
#      runs an actor validated in the virtual environment, with a reward that asks
#      for an upright pole, reward.theta_weight = 1) on the paper's cart-pole
#      (seed 10, 150 real episodes); `imb train` tests best.imb and final.imb
#      on the plant (100 noise-free episodes) and keeps the one that passed as
#      deployed.imb, or exits non-zero when none did; meanwhile the firmware
#      (fw_link_loop, Cortex-M4F by default) is cross-built, once: it does not
#      depend on the trained blob, which reaches it over the link,
#   3. keep the better predictor as the blob's VE: the trained one or the plant's
#      linearisation written as a VE (`imb ve choose`: the lower open-loop error over
#      the bridging horizon on held-out rollouts; docs/failsafe.md), then evaluate
#      the blob on the plant, float and quantised to fixed point,
#   4. run the in-process fault-injection campaign on it (every scenario x every strategy),
#   5. deploy the blob to the firmware under QEMU over the emulated UART (`imb deploy
#      --flash`: the target's deploy slots are a flash image file that outlives QEMU), then
#      run host-in-the-loop (`imb hil`) with the target booting the deployed blob from that
#      image (it is asked which blob it runs): the plant here, 10 % frame loss both ways and
#      a 0.5 s sensor blackout every 4 s (targets/fault_host/scenarios/hil_default.toml),
#      plus the fault-free case, episodes shared by two QEMUs (same results as one),
#   6. embed the fixed-point blob as a C array for firmware.
# It fails (exit 1, a plain message) when training produced no blob that passed, when the
# device refused the deploy, or when the fault-free survival, in-process or host-in-the-loop,
# is below 95 %. A blob whose control configuration (period, bridging horizon) differs from
# the firmware's built-in one is refused by the device (`unsupported`); then, and only then,
# the firmware is built with the blob embedded instead (`imb hil --blob`, one build a blob).
# Each phase prints its wall and CPU time, and a summary at the end.
# Options (environment variables):
#   IMB_PLANT=NAME         the plant (default cartpole, as above; pendulum: Gymnasium's Pendulum-v1,
#                          40 real episodes, no reward.theta_weight, its own firmware build
#                          build/host/hil-firmware-pendulum, its scenarios core/plants/pendulum/scenarios,
#                          host-in-the-loop episodes of 400 steps)
#   IMB_OUT=DIR            results (default runs/main)
#   IMB_BLOB=FILE          your own float blob: skips training (step 2)
#   IMB_EPISODES=N         real training episodes (default 150); IMB_VARIANT=NAME (default imb-gated-early)
#   IMB_THETA_WEIGHT=W     reward.theta_weight (default 1; 0 = the paper's +1 per step)
#   IMB_TARGET=BOARD       mps2-an386 (Cortex-M4F, float; default) or mps2-an385 (Cortex-M3, Fixed16)
#   IMB_SCENARIO=FILE      the host-in-the-loop fault scenario (default hil_default.toml)
#   IMB_HIL_EPISODES=N     host-in-the-loop episodes per scenario (default 5; 2000 steps each)
#   IMB_HIL_JOBS=N         QEMUs sharing them (default 2)
#   IMB_CAMPAIGN=0         skip the in-process campaign (step 4)
#   IMB_KEY_DIR=DIR        the deploy key's folder (default ~/.config/imbrt; made on first use, never in IMB_OUT)
#   IMB_SECURITY_VERSION=N the signed blob's security version (default 1; the device refuses lower ones)
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/phase_timing.sh
phase "setup and build (host preset)"
bash scripts/setup.sh
cmake --preset host >/dev/null
cmake --build --preset host --target imb  # all the job runs; the tests are scripts/test.sh's
imb=build/host/bin/imb
plant=${IMB_PLANT:-cartpole}
# What differs by plant: the flags naming it, its firmware folder, scenarios, episode lengths.
if [ "$plant" = cartpole ]; then
  plant_flag=() fw_folder=hil-firmware scenario_dir=targets/fault_host/scenarios
  default_episodes=150 hil_steps=2000
else
  plant_flag=(--plant "$plant") fw_folder=hil-firmware-$plant
  scenario_dir=core/plants/$plant/scenarios default_episodes=40 hil_steps=400
  [ -d "$scenario_dir" ] || { echo "main: IMB_PLANT=$plant: no $scenario_dir" >&2; exit 2; }
fi
out=${IMB_OUT:-runs/main}
episodes=${IMB_EPISODES:-$default_episodes}
variant=${IMB_VARIANT:-imb-gated-early}
theta_weight=${IMB_THETA_WEIGHT:-1}
# reward.theta_weight is the cart-pole's reward (refused for another plant).
if [ "$plant" = cartpole ]; then reward_set=(--set "reward.theta_weight=$theta_weight") reward_text=", reward.theta_weight=$theta_weight"
else reward_set=() reward_text=" on the $plant"; fi
target=${IMB_TARGET:-mps2-an386}
scenario=${IMB_SCENARIO:-$scenario_dir/hil_default.toml}
hil_episodes=${IMB_HIL_EPISODES:-5}
hil_jobs=${IMB_HIL_JOBS:-2}
case "$target" in mps2-an385) cpu=m3 ;; *) cpu=m4 ;; esac
# The firmware's folder next to imb's build: imb deploy's default, and the ctest fixture's.
fw_build=build/host/$fw_folder/$cpu
mkdir -p "$out"

step() { phase "$@"; }
# survival_of CSV SCENARIO: its ve-bridging survival; at_least FRACTION VALUE: VALUE >= FRACTION.
survival_of() { awk -F, -v s="$2" '$1 == s && $2 == "ve-bridging" { print $5 }' "$1"; }
at_least() { awk -v s="${2:-0}" -v t="$1" 'BEGIN { exit !(s >= t) }'; }

# The deploy key (docs/security.md): made on first use, kept outside the
# repository and the results ($IMB_KEY_DIR, else ~/.config/imbrt); the
# firmware is a release build with its public half, so it runs only blobs
# signed with it.
export IMB_KEY_DIR=${IMB_KEY_DIR:-${XDG_CONFIG_HOME:-$HOME/.config}/imbrt}
if [ ! -f "$IMB_KEY_DIR/deploy.key" ]; then
  step "a deploy key on first use: $IMB_KEY_DIR/deploy.key (private, 0600) and deploy.pub"
  "$imb" key new
fi
security_version=${IMB_SECURITY_VERSION:-1}

# Cross-built while the next phase runs (an up-to-date build is a no-op).
if [ "$plant" = cartpole ]; then fw_kind=(release); else fw_kind=(release "$plant"); fi
background firmware "$out/firmware-build.log" bash scripts/hil_firmware.sh "$cpu" "$fw_build" "$PWD/$imb" \
  "$IMB_KEY_DIR/deploy.pub" "${fw_kind[@]}"

if [ -n "${IMB_BLOB:-}" ]; then
  step "your blob $IMB_BLOB (IMB_BLOB set: no training)"
  mkdir -p "$out/train"
  cp "$IMB_BLOB" "$out/train/deployed.imb"
else
  step "train: $variant$reward_text, seed 10, $episodes real episodes -> $out/train (the firmware builds meanwhile)"
  if ! "$imb" train "${plant_flag[@]}" --variant "$variant" --seed 10 --episodes "$episodes" "${reward_set[@]}" \
      --out "$out/train" --require-pass; then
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

step "choose the VE: the trained one or the plant's linearisation, by the error over the bridging horizon"
"$imb" ve choose "$out/train/deployed.imb" --out "$out/deployed.imb"
blob=$out/deployed.imb

step "evaluate the deployed blob on the plant (no exploration noise)"
"$imb" eval "${plant_flag[@]}" "$blob" --episodes 20

step "quantise to fixed point (int16, Q-formats from calibration) and evaluate"
"$imb" blob quantize "$blob" "$out/deployed_fixed.imb"
"$imb" eval "${plant_flag[@]}" "$out/deployed_fixed.imb" --episodes 20

if [ "${IMB_CAMPAIGN:-1}" != 0 ]; then
  step "in-process fault-injection campaign (sensor loss, blackouts, stuck, NaN, packet loss, ...)"
  "$imb" campaign --blob "$blob" --episodes 20 --out "$out/campaign"
  # A controller that does not survive the fault-free case is no result to hand over.
  nominal=$(survival_of "$out/campaign/campaign.csv" nominal)
  if ! at_least 0.95 "$nominal"; then
    echo "FAILED: the deployed controller survived only ${nominal:-?} of the fault-free campaign episodes" \
         "($out/campaign/campaign.md); nothing is handed over." >&2
    exit 1
  fi
fi

blob_on_target=$blob
if [ "$cpu" = m3 ]; then blob_on_target=$out/deployed_fixed.imb; fi  # the M3 runs Fixed16
signed_blob=${blob_on_target%.imb}.signed.imb
step "sign $(basename "$blob_on_target") (security version $security_version) and deploy it over the link to the" \
     "$target release firmware (flash image $out/flash.img)"
"$imb" blob sign "$blob_on_target" "$signed_blob" --security-version "$security_version"
await firmware
rm -f "$out/flash.img"  # a blank flash: the run does not depend on an earlier one
hil_source=(--blob "$signed_blob" --firmware "$fw_build/bin/fw_link_loop.elf" --flash "$out/flash.img")
deployed=1
"$imb" deploy --target "$target" --firmware "$fw_build/bin/fw_link_loop.elf" --flash "$out/flash.img" \
  --key "$IMB_KEY_DIR/deploy.pub" --steps 150 "$signed_blob" 2>"$out/deploy.err" || deployed=0
grep -v "terminating on signal" "$out/deploy.err" >&2 || true  # its progress and errors (QEMU's stop notice aside)
if [ $deployed = 0 ]; then
  if ! grep -q "the device refused: unsupported" "$out/deploy.err"; then
    echo "FAILED: the deploy over the link did not complete ($out/deploy.err); nothing is handed over." >&2
    exit 1
  fi
  echo "(the blob's control configuration is not the firmware's built-in one: building a firmware with it embedded)"
  hil_source=(--blob "$blob")
fi

step "host-in-the-loop under QEMU on $target: $hil_episodes episodes x $hil_steps steps, fault-free and" \
     "$(basename "$scenario"), $hil_jobs QEMUs"
"$imb" hil --target "$target" "${hil_source[@]}" --scenario "$scenario_dir/nominal.toml" \
  --scenario "$scenario" --episodes "$hil_episodes" --steps "$hil_steps" --jobs "$hil_jobs" --out "$out/hil"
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
  train/deployed.imb                        the tested float blob (actor + trained VE + LQR fallback)
  deployed.imb, deployed_fixed.imb          it with the chosen VE (deployed), and its fixed-point twin
  *.signed.imb                              the deployed blob signed with your key ($IMB_KEY_DIR, not in $out)
  campaign/campaign.md, campaign/*.png      in-process fault campaign table and the bridged-blackout plot
  flash.img                                 the target's flash image: the deployed blob in its slot
  hil/hil.md, hil/comparison.md, hil/*.png  host-in-the-loop survival on $target, vs in-process, the traced blackout
  imbrt_policy.c/.h                         the fixed-point blob as a const array for firmware
DONE
