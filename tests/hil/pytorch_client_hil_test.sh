#!/usr/bin/env bash
# The PyTorch client on the firmware (issue 25, item 4; README "Bring your own
# policy"): the actor trained in PyTorch is imported, given a VE fitted from
# a log of itself exploring, deployed over the emulated UART to a firmware
# built once without it, and run host-in-the-loop with link faults: on the
# M4F as float, on the M3 quantised to Fixed16.
#   tests/hil/pytorch_client_hil_test.sh IMB MACHINE FIRMWARE_BUILD_DIR
set -uo pipefail
imb=$1 machine=$2 firmware=$3/bin/fw_link_loop.elf
root=$(cd "$(dirname "$0")/../.." && pwd)
scenario=$root/targets/fault_host/scenarios/hil_default.toml
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
run() { "$imb" "$@" >"$tmp/out" 2>"$tmp/err" || fail "imb $* exited $?: $(tail -5 "$tmp/err")"; }

run blob import "$tmp/actor.imb" --actor "$root/tests/data/pytorch_actor.onnx" --plant cartpole
run ve log "$tmp/actor.imb" "$tmp/log.csv" --rows 6000 --seed 3
run ve fit "$tmp/log.csv" "$tmp/mine.imb" --base "$tmp/actor.imb" --members 2 --steps 3000 --horizon 10
blob=$tmp/mine.imb
if [ "$machine" = mps2-an385 ]; then  # the M3 runs Fixed16
  run blob quantize "$tmp/mine.imb" "$tmp/mine_fixed.imb"
  blob=$tmp/mine_fixed.imb
fi

# The firmware runs its built-in (trained) blob until the deploy switches it to ours.
run deploy --target "$machine" --firmware "$firmware" --flash "$tmp/flash.img" --steps 120 "$blob"
grep -q "switched" "$tmp/out" || fail "the deploy did not switch: $(cat "$tmp/out")"
crc=$(python3 -c 'import sys, struct; print("%08x" % struct.unpack("<I", open(sys.argv[1], "rb").read()[-4:])[0])' "$blob")

# Host-in-the-loop on the deployed blob: 10 % loss both ways and a 0.5 s blackout every 4 s.
run hil --target "$machine" --blob "$blob" --firmware "$firmware" --flash "$tmp/flash.img" \
  --scenario "$scenario" --episodes 2 --steps 600 --out "$tmp/hil"
grep -q "CRC-32 trailer \*\*0x$crc\*\*" "$tmp/hil/hil.md" || fail "hil.md does not name the deployed blob's CRC $crc"
grep -q '^hil_default,ve-bridging,2,2,1.0000,' "$tmp/hil/campaign.csv" ||
  fail "the imported actor did not survive both HIL episodes: $(cat "$tmp/hil/campaign.csv")"
echo "pytorch_client_hil $machine: ok"
