#!/usr/bin/env bash
# Signed deploys end to end on the release firmware under QEMU (docs/security.md):
# a throwaway key, a release fw_link_loop built with its public half, then
# `imb deploy --flash`: an unsigned blob refused (unsigned_refused), a blob
# signed with another key refused by the device (wrong_key), the signed blob
# switched, a replay of it at a lower security version refused (old_version),
# ROLLBACK to the built-in blob (version 0) refused (old_version); the device
# keeps running the signed blob throughout, and says it is a release build.
#   tests/hil/signed_deploy_test.sh IMB BUILD_DIR
set -uo pipefail
imb=$1 build=$2
root=$(cd "$(dirname "$0")/../.." && pwd)
blob=$(ls "$root"/tests/data/trained_*.imb | head -n 1)  # the firmware's built-in float blob
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

"$imb" key new "$tmp/k.key" >/dev/null || fail "key new"
"$imb" key new "$tmp/other.key" >/dev/null || fail "key new (other)"
bash "$root/scripts/hil_firmware.sh" m4 "$build" "$imb" "$tmp/k.key.pub" release >/dev/null || fail "firmware build"
fw=$build/bin/fw_link_loop.elf
"$imb" blob sign "$blob" "$tmp/v2.imb" --key "$tmp/k.key" --security-version 2 >/dev/null || fail "sign v2"
"$imb" blob sign "$blob" "$tmp/v1.imb" --key "$tmp/k.key" --security-version 1 >/dev/null || fail "sign v1"
"$imb" blob sign "$blob" "$tmp/x.imb" --key "$tmp/other.key" --security-version 3 >/dev/null || fail "sign other"

# deploy CODE NEEDLE ARGS...: imb deploy exits CODE and prints NEEDLE.
deploy() {
  local code=$1 needle=$2; shift 2
  "$imb" deploy --target mps2-an386 --firmware "$fw" --flash "$tmp/flash.img" --steps 40 "$@" >"$tmp/out" 2>"$tmp/err"
  local rc=$?
  [ $rc -eq "$code" ] || fail "imb deploy $* exited $rc, not $code: $(cat "$tmp/out" "$tmp/err")"
  grep -q -- "$needle" "$tmp/out" "$tmp/err" || fail "imb deploy $*: no '$needle': $(cat "$tmp/out" "$tmp/err")"
  grep -q "firmware: release build" "$tmp/out" || fail "imb deploy $*: the HELLO did not say release build"
}
deploy 1 "refused (unsigned_refused)" "$blob"
deploy 1 "refused (wrong_key)" --key "$tmp/other.key.pub" "$tmp/x.imb"
deploy 0 "signed (security version 2" --key "$tmp/k.key.pub" "$tmp/v2.imb"
deploy 1 "refused (old_version)" --key "$tmp/k.key.pub" "$tmp/v1.imb"
deploy 1 "rollback before period .*: refused (old_version)" --rollback
# The host refuses an image it can tell is bad before sending anything.
head -c 30000 "$tmp/v2.imb" >"$tmp/cut.imb"
"$imb" deploy --target mps2-an386 --firmware "$fw" --steps 40 --key "$tmp/k.key.pub" "$tmp/cut.imb" >"$tmp/out" 2>"$tmp/err"
[ $? -eq 1 ] && grep -q "cut.imb: refused: truncated" "$tmp/err" || fail "a truncated image was not refused by the host: $(cat "$tmp/err")"
echo "signed deploys: unsigned, other key, old version, rollback below the minimum refused; signed v2 switched"
