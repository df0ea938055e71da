#!/usr/bin/env bash
# `imb hil` end to end on a short run (one scenario, one 300-step episode) with
# the firmware the hil_firmware fixture built, and its errors (exit 2: usage; 1: a bad file).
#   tests/hil/hil_cli_test.sh IMB FIRMWARE_BUILD_DIR
set -uo pipefail
imb=$1 fw_build=$2
root=$(cd "$(dirname "$0")/../.." && pwd)
blob=$root/tests/data/trained_cartpole.imb
scenario=$root/targets/fault_host/scenarios/hil_default.toml
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

# expect_exit CODE NEEDLE ARGS...: exit CODE and an error line containing NEEDLE.
expect_exit() {
  local code=$1 needle=$2; shift 2
  "$imb" hil "$@" >"$tmp/out" 2>"$tmp/err"
  local rc=$?
  [ $rc -eq "$code" ] || fail "imb hil $* exited $rc, not $code: $(cat "$tmp/err")"
  grep -q "imb hil: error: .*$needle" "$tmp/err" || fail "imb hil $*: no error naming '$needle': $(cat "$tmp/err")"
}
# docs/cli.md: the command line alone wrong is 2; a missing or refused file is 1.
expect_exit 2 "mps2-an999" --target mps2-an999 --blob "$blob" --out "$tmp/o1"
expect_exit 2 "episodes" --episodes 0 --blob "$blob" --out "$tmp/o1"
expect_exit 1 "nope.imb" --blob "$tmp/nope.imb" --out "$tmp/o2"
printf 'name = "bad"\n[link.loss]\nprobabilty = 0.1\n' >"$tmp/bad.toml"
expect_exit 1 "bad.toml.*probabilty" --blob "$blob" --scenario "$tmp/bad.toml" --out "$tmp/o3"
[ ! -e "$tmp/o1" ] && [ ! -e "$tmp/o2" ] && [ ! -e "$tmp/o3" ] || fail "a refused command created its output folder"

# No firmware and --no-build: a failure (1) that names the command to run.
"$imb" hil --blob "$blob" --build-dir "$tmp/nofw" --no-build --episodes 1 --steps 10 --out "$tmp/o4" 2>"$tmp/err"
rc=$?
[ $rc -eq 1 ] || fail "missing firmware exited $rc, not 1"
grep -q "cmake --build" "$tmp/err" || fail "missing firmware: the command to build it is not named: $(cat "$tmp/err")"

# The short run.
"$imb" hil --target mps2-an386 --blob "$blob" --scenario "$scenario" --episodes 1 --steps 300 \
  --build-dir "$fw_build" --no-build --out "$tmp/run" 2>"$tmp/err"
rc=$?
[ $rc -eq 0 ] || fail "imb hil exited $rc: $(cat "$tmp/err")"
for f in hil.md campaign.csv comparison.md comparison.csv blackout.png; do
  [ -s "$tmp/run/$f" ] || fail "$f missing or empty"
done
grep -q "episode 1/1" "$tmp/err" || fail "no progress on stderr"
grep -q '^hil_default,ve-bridging,1,1,1.0000,' "$tmp/run/campaign.csv" || fail "campaign.csv: $(cat "$tmp/run/campaign.csv")"
grep -q '^hil_default,1,1,' "$tmp/run/comparison.csv" || fail "comparison.csv: $(cat "$tmp/run/comparison.csv")"
crc=$(python3 -c 'import sys, struct; print("%08x" % struct.unpack("<I", open(sys.argv[1], "rb").read()[-4:])[0])' "$blob")
grep -q "CRC-32 trailer \*\*0x$crc\*\*" "$tmp/run/hil.md" || fail "hil.md does not name the blob's CRC-32 trailer $crc"

# A firmware built once (--firmware): the target must run --blob; --flash needs --firmware.
expect_exit 2 "flash needs --firmware" --blob "$blob" --flash "$tmp/none.img" --out "$tmp/o5"
expect_exit 1 "none.img" --blob "$blob" --firmware "$fw_build/bin/fw_link_loop.elf" --flash "$tmp/none.img" --out "$tmp/o5"
python3 - "$blob" "$tmp/moved.imb" <<'MOVE'
import struct, sys, zlib
b = bytearray(open(sys.argv[1], "rb").read())
b[len(b) // 2] ^= 1  # one weight's lowest mantissa bit: another valid blob
b[-4:] = struct.pack("<I", zlib.crc32(bytes(b[:-4])))
open(sys.argv[2], "wb").write(b)
MOVE
expect_exit 1 "runs the blob with CRC trailer $crc, not" --blob "$tmp/moved.imb" \
  --firmware "$fw_build/bin/fw_link_loop.elf" --episodes 1 --steps 10 --out "$tmp/o6"
# imb deploy --flash: a file of another size than the board's 16 MiB machine RAM is refused (1).
truncate -s 1M "$tmp/small.img"
"$imb" deploy --target mps2-an386 --firmware "$fw_build/bin/fw_link_loop.elf" --flash "$tmp/small.img" --rollback \
  >/dev/null 2>"$tmp/err"
rc=$?
[ $rc -eq 1 ] && grep -q "small.img: not a flash image" "$tmp/err" || fail "a 1 MiB flash image: exit $rc, $(cat "$tmp/err")"

echo "hil_cli: ok"
