#!/usr/bin/env bash
# imb hil and imb deploy select the plant by the blob's plant_id (issue 21):
# the pendulum's firmware runs a short pendulum HIL episode with the pendulum's
# own scenario, and a blob for one plant sent to the other plant's firmware is
# refused (exit 1) naming the file, the blob's plant and the firmware's.
#   tests/hil/hil_plant_test.sh IMB MACHINE CARTPOLE_FIRMWARE_BUILD PENDULUM_FIRMWARE_BUILD
set -uo pipefail
imb=$1 machine=$2 cartpole_fw=$3/bin/fw_link_loop.elf pendulum_build=$4
pendulum_fw=$pendulum_build/bin/fw_link_loop.elf
root=$(cd "$(dirname "$0")/../.." && pwd)
pendulum=$root/tests/data/trained_pendulum.imb cartpole=$root/tests/data/trained_cartpole.imb
if [ "$machine" = mps2-an385 ]; then  # the M3 runs Fixed16: the blobs its firmware builds embed
  pendulum=$pendulum_build/targets/mps2/generated/trained_fixed.imb
  cartpole=$(dirname "$(dirname "$cartpole_fw")")/targets/mps2/generated/trained_fixed.imb
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

# refused CMD NEEDLE ARGS...: exit 1 and one error line containing NEEDLE.
refused() {
  local cmd=$1 needle=$2; shift 2
  "$imb" "$cmd" "$@" >"$tmp/out" 2>"$tmp/err"
  local rc=$?
  [ $rc -eq 1 ] || fail "imb $cmd $* exited $rc, not 1: $(cat "$tmp/err")"
  grep -qF "imb $cmd: error: $needle" "$tmp/err" || fail "imb $cmd $*: no error '$needle': $(cat "$tmp/err")"
}
refused deploy "$pendulum: blob is for plant 'pendulum', the firmware runs 'cartpole'" \
  --target "$machine" --firmware "$cartpole_fw" --steps 20 "$pendulum"
refused deploy "$cartpole: blob is for plant 'cartpole', the firmware runs 'pendulum'" \
  --target "$machine" --firmware "$pendulum_fw" --steps 20 "$cartpole"
refused hil "$pendulum: blob is for plant 'pendulum', the firmware runs 'cartpole'" \
  --target "$machine" --blob "$pendulum" --firmware "$cartpole_fw" --episodes 1 --steps 20 --out "$tmp/o1"
refused hil "$cartpole: blob is for plant 'cartpole', the firmware runs 'pendulum'" \
  --target "$machine" --blob "$cartpole" --firmware "$pendulum_fw" --episodes 1 --steps 20 --out "$tmp/o2"
[ ! -e "$tmp/o1/hil.md" ] && [ ! -e "$tmp/o2/hil.md" ] || fail "a refused imb hil wrote its results"

# The pendulum end to end: its firmware, its scenario (10-step blackouts from step 100), 300 steps.
[ "$machine" = mps2-an385 ] && blob=$root/tests/data/trained_pendulum.imb || blob=$pendulum
"$imb" hil --target "$machine" --blob "$blob" --scenario "$root/core/plants/pendulum/scenarios/hil_default.toml" \
  --episodes 1 --steps 300 --build-dir "$pendulum_build" --no-build --out "$tmp/run" 2>"$tmp/err"
rc=$?
[ $rc -eq 0 ] || fail "imb hil (pendulum) exited $rc: $(cat "$tmp/err")"
grep -q '^hil_default,ve-bridging,1,1,1.0000,' "$tmp/run/campaign.csv" || fail "campaign.csv: $(cat "$tmp/run/campaign.csv")"
grep -qF 'worst \|θ\| once up' "$tmp/run/hil.md" || fail "hil.md reports no pendulum channel: $(cat "$tmp/run/hil.md")"
# A deploy of the pendulum's own blob to its firmware (then back).
"$imb" deploy --target "$machine" --firmware "$pendulum_fw" --steps 60 --rollback "$pendulum" >"$tmp/out" 2>"$tmp/err" ||
  fail "imb deploy (pendulum) failed: $(cat "$tmp/out" "$tmp/err")"
grep -q "deploy before period 20: switched" "$tmp/out" || fail "imb deploy (pendulum): $(cat "$tmp/out")"
echo "hil_plant: ok ($machine)"
