#!/usr/bin/env bash
# No generic folder names a plant (issue 21; docs/architecture.md, "Adding a
# plant"). A plant lives in its own files: core/plants/<plant>/ and
# sim/<plant>.hpp. Every other file of the code folders (core, hal, sim, tools,
# targets, scripts, bench without its results, the top CMakeLists.txt) that
# names a plant (any folder name under core/plants/, spelt with or without a
# separator between its letters, any case) is a debt, listed in
# tests/layering/plant_name_allowlist.txt. A ratchet: a file that names a plant
# and is not listed fails, and so does a listed file that no longer does
# (take it off the list), so the list only shrinks.
# Optional argument: the tree to check (default: this repository); --print
# prints the files that name a plant (to write the list once) and exits.
set -uo pipefail
print=0
[ "${1:-}" = --print ] && { print=1; shift; }
root=${1:-$(cd "$(dirname "$0")/.." && pwd)}
cd "$root" || exit 2
allowlist=tests/layering/plant_name_allowlist.txt
plants=$(for d in core/plants/*/; do basename "$d"; done)
# "abc" -> a[-_ ]?b[-_ ]?c: the name with an optional separator between letters.
pattern=$(for p in $plants; do echo "$p" | sed 's/./&[-_ ]?/g; s/\[-_ \]?$//'; done | paste -sd'|')
# The registry (tools/plants/plant_registry.hpp) is the one generic file that
# lists plants, by design: a plant's one registration line.
plant_files=$( (for p in $plants; do echo "^core/plants/$p/"; echo "^sim/$p\\.hpp\$"; done;
                echo "^tools/plants/plant_registry\\.hpp\$") | paste -sd'|')
found=$(find core hal sim tools targets scripts bench CMakeLists.txt -type f -not -path 'bench/results/*' \
          -not -name '*.pyc' 2>/dev/null | sort | xargs grep -liE "$pattern" 2>/dev/null | grep -vE "$plant_files")
[ $print -eq 1 ] && { echo "$found"; exit 0; }
[ -f "$allowlist" ] || { echo "plant names: no $allowlist"; exit 2; }
listed=$(grep -vE '^\s*(#|$)' "$allowlist" | sort)
status=0
new=$(comm -23 <(echo "$found") <(echo "$listed") | grep -v '^$')
if [ -n "$new" ]; then
  echo "plant names: these files outside a plant's folder name a plant (make them generic over the profile, or move the plant-specific part into core/plants/<plant>/ or sim/<plant>.hpp):"
  echo "$new"
  status=1
fi
gone=$(comm -13 <(echo "$found") <(echo "$listed") | grep -v '^$')
if [ -n "$gone" ]; then
  echo "plant names: these files no longer name a plant; take them off $allowlist:"
  echo "$gone"
  status=1
fi
[ $status -eq 0 ] && echo "plant names: ok ($(echo "$listed" | grep -c .) files still name a plant; the list may only shrink)"
exit $status
