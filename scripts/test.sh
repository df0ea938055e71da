#!/usr/bin/env bash
# Builds imbrt with the host preset and runs the whole test suite.
#   scripts/test.sh            Release build + tests (the README's test command)
#   scripts/test.sh --debug    also the AddressSanitizer/UBSan build + tests
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake --workflow --preset host
if [ "${1:-}" = "--debug" ]; then
  cmake --workflow --preset host-debug
fi
