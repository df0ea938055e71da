#!/usr/bin/env bash
# Main job: set up, build, and run the end-to-end demo on sensible defaults.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake --preset host >/dev/null
cmake --build --preset host
echo "imb built at build/host/bin/imb"
