#!/usr/bin/env bash
# `imb deploy` and `imb hil`: flags each fine alone but inconsistent together
# are a usage error (exit 2) naming them, found before any file is read, any
# QEMU starts or any folder is made; so are scenarios of one name. No firmware
# needed: every case is refused first.
#   tests/hil/flag_consistency_test.sh IMB
set -uo pipefail
imb=$1
root=$(cd "$(dirname "$0")/../.." && pwd)
blob=$root/tests/data/trained_cartpole.imb
scenarios=$root/targets/fault_host/scenarios
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

# expect COMMAND CODE NEEDLE... -- ARGS...: exit CODE and an error line holding every NEEDLE.
expect() {
  local command=$1 code=$2 needles=()
  shift 2
  while [ "$1" != -- ]; do needles+=("$1"); shift; done
  shift
  "$imb" "$command" "$@" >"$tmp/out" 2>"$tmp/err"
  local rc=$?
  [ $rc -eq "$code" ] || fail "imb $command $* exited $rc, not $code: $(cat "$tmp/err")"
  local needle
  for needle in "${needles[@]}"; do
    grep -q -- "imb $command: error: .*$needle" "$tmp/err" || fail "imb $command $*: no error naming '$needle': $(cat "$tmp/err")"
  done
}

# imb deploy: the blob goes over before period --at of the --steps periods (0 .. steps-1);
# an --at at or past the end sends nothing, so the command line is wrong.
nofw=(--target mps2-an386 --firmware "$tmp/no-firmware.elf")
expect deploy 2 "--at 500" "--steps 300" -- "${nofw[@]}" --steps 300 --at 500 "$blob"
expect deploy 2 "--at 300" "--steps 300" -- "${nofw[@]}" --steps 300 --at 300 "$blob"
expect deploy 2 "--at 120" "--steps 120" -- "${nofw[@]}" --steps 120 --at 120 --rollback
# A usage error comes before the files: the blob is not even read.
expect deploy 2 "--at 9" "--steps 5" -- "${nofw[@]}" --steps 5 --at 9 "$tmp/missing.imb"
# The last period is still a period: the command goes on, to the missing firmware (1).
expect deploy 1 "no-firmware.elf" -- "${nofw[@]}" --steps 300 --at 299 "$blob"

# imb hil: two scenarios of one name would be two rows of one name in every table.
# The same file twice is seen on the command line (2); two files of one name only
# once they are read (1: docs/cli.md), the error naming both.
expect hil 2 "--scenario $scenarios/hil_default.toml is given twice" -- --blob "$blob" \
  --scenario "$scenarios/hil_default.toml" --scenario "$scenarios/hil_default.toml" --out "$tmp/h1"
cp "$scenarios/hil_default.toml" "$tmp/copy.toml"
expect hil 1 "$tmp/copy.toml: .*'hil_default'.*$scenarios/hil_default.toml" -- --blob "$blob" \
  --scenario "$scenarios/hil_default.toml" --scenario "$tmp/copy.toml" --out "$tmp/h2"
[ ! -e "$tmp/h1" ] && [ ! -e "$tmp/h2" ] || fail "a refused hil command created its output folder"

echo "flag consistency: ok"
