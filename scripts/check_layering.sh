#!/usr/bin/env bash
# core/ must stand alone: no includes from hal/, targets/ or tools/, and none of
# the constructs that allocate, throw or need an OS; tools/ areas include one
# way only. Prints each violation.
set -uo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
status=0
report() { echo "layering: $1"; echo "$2"; status=1; }

hits=$(grep -rnE '#\s*include\s*[<"](hal|targets|tools)/' core hal 2>/dev/null | grep -v '^hal/.*"hal/' | grep -E '^core/|^hal/.*(targets|tools)/')
[ -n "$hits" ] && report "core/ or hal/ includes a layer above it" "$hits"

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
tools_arrow common 'imb|blob|train|experiments|campaign'
tools_arrow blob 'train|experiments|campaign'
tools_arrow train 'experiments|campaign'
tools_arrow experiments 'campaign'

[ $status -eq 0 ] && echo "layering: ok ($(find core -name '*.hpp' | wc -l) core headers checked)"
exit $status
