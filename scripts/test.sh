#!/usr/bin/env bash
# Builds imbrt with the host preset and runs the whole test suite.
#   scripts/test.sh            Release build + tests (the README's test command)
#   scripts/test.sh --debug    also the AddressSanitizer/UBSan build + tests
#   scripts/test.sh --cross    also the aarch64 cross build, its tests under
#                              qemu-aarch64 (about 6 minutes on 2 cores, so not
#                              in the default run)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake --workflow --preset host
case "${1:-}" in
  --debug) cmake --workflow --preset host-debug ;;
  --cross) cmake --workflow --preset aarch64 ;;
  "") ;;
  *) echo "test.sh: unknown option '$1' (--debug or --cross)" >&2; exit 2 ;;
esac
