#!/usr/bin/env bash
# The include arrows point one way (docs/architecture.md):
#   tools/ -> sim/, core/ ;  targets/ -> hal/, core/, sim/ (fault_host also tools/common) ;  hal/ -> core/ ;  sim/ -> core/
#   inside core/: plants/ -> control/, blob/, nn/, base/ ; control/, blob/, nn/ -> base/ ; signature/ -> blob/, base/ (and libsodium) ; base/ -> nothing
#   inside tools/: common <- blob <- train <- experiments; campaign on top, hil over campaign
# and core/ uses none of the constructs that allocate, throw or need an OS.
# Prints each violation and exits 1. Optional argument: the tree to check
# (default: this repository), so a test can check a tree with a planted error.
set -uo pipefail
root=${1:-$(cd "$(dirname "$0")/.." && pwd)}
cd "$root" || exit 2
status=0
report() { echo "layering: $1"; echo "$2"; status=1; }

# forbid DIR PATTERN WHAT: no file under DIR includes a path matching PATTERN.
forbid() {
  local hits
  hits=$(grep -rnE "#\s*include\s*[<\"]$2" "$1" 2>/dev/null)
  [ -n "$hits" ] && report "$3" "$hits"
}

forbid core '(hal|targets|tools|sim|tests|bench)/' "core/ includes a layer above it"
forbid hal '(targets|tools|sim|tests)/' "hal/ includes a layer above it"
forbid sim '(hal|targets|tools|tests)/' "sim/ includes a layer above it"
forbid targets/mps2 '(tools|tests)/' "the firmware includes host code"
forbid targets '(tools/(blob|train|experiments|campaign|hil|imb)|tests)/' "targets/ include host tools (tools/common's host helpers are allowed on the host target)"
for generic in core/base core/nn core/blob core/control core/signature; do
  forbid "$generic" 'core/plants/' "$generic is generic: it may not name a plant"
done
forbid core/base 'core/(nn|blob|control|plants)/' "core/base/ depends on nothing else in core/"

code=$(grep -rnE '\b(malloc|calloc|realloc|free)\s*\(|\bnew\s+[A-Za-z_(]|\bdelete\b|\bthrow\b|\btry\s*\{|\bcatch\s*\(|dynamic_cast|typeid|std::(vector|string|map|unordered_map|function|shared_ptr|unique_ptr|thread|mutex|cout|cerr)\b|#\s*include\s*<(iostream|fstream|thread|mutex|chrono|filesystem|vector|string|map|functional|memory)>' core 2>/dev/null | grep -vE '^\S+:[0-9]+:\s*//')
[ -n "$code" ] && report "core/ uses a construct that allocates, throws or needs an OS" "$code"

# tools/: arrows one way. common uses no other area; blob none above it;
# train not the harness or the campaign that build on it (tools/imb/commands.hpp,
# the registration contract, is for every area).
tools_arrow() {  # FOLDER FORBIDDEN-AREAS-REGEX
  local hits
  hits=$(grep -rnE "#\s*include\s*\"tools/($2)/" "tools/$1" 2>/dev/null)
  [ -n "$hits" ] && report "tools/$1 includes tools/{$2}, an area that builds on it" "$hits"
}
tools_arrow common 'imb|blob|train|experiments|campaign|hil'
tools_arrow blob 'train|experiments|campaign|hil'
tools_arrow train 'experiments|campaign|hil'
tools_arrow experiments 'campaign|hil'
tools_arrow campaign 'hil'

[ $status -eq 0 ] && echo "layering: ok ($(find core -name '*.hpp' | wc -l) core headers checked)"
exit $status
