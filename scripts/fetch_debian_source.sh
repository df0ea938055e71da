#!/usr/bin/env bash
# One way to fetch a Debian 12 source package for the firmware build: from
# Debian's archive into a cache folder outside the source tree, every file
# checked against the SHA-256 its caller pins (the sums the .dsc lists),
# Debian's patch series applied, the unpacked folder printed. Idempotent: a
# complete unpacked copy is reused. Sourced by scripts/fetch_<package>.sh:
#   fetch_debian_source NAME POOL_URL UNPACKED_DIR_NAME CACHE_DIR_NAME \
#       ORIG_FILE ORIG_SHA256 DEBIAN_FILE DEBIAN_SHA256
# Cache: $IMB_CACHE_DIR, else ${XDG_CACHE_HOME:-$HOME/.cache}/imbrt.
# Safe to run concurrently (parallel firmware fixtures on a fresh cache): one
# fetch a package at a time, under a lock file beside its folder.
fetch_debian_source() {
  local name=$1 pool=$2 unpacked=$3 cache_name=$4
  local -A sha256=([$5]=$6 [$7]=$8)
  local orig=$5 debian=$7
  local cache=${IMB_CACHE_DIR:-${XDG_CACHE_HOME:-$HOME/.cache}/imbrt}
  local source_dir="$cache/$cache_name"
  if [ -f "$source_dir/.imbrt-complete" ]; then
    echo "$source_dir"
    return 0
  fi
  mkdir -p "$cache/downloads"
  local lock_fd
  exec {lock_fd}>"$cache/$cache_name.lock"
  flock "$lock_fd"
  if [ -f "$source_dir/.imbrt-complete" ]; then  # another fetch finished while this one waited
    exec {lock_fd}>&-
    echo "$source_dir"
    return 0
  fi
  local file target
  for file in "$orig" "$debian"; do
    target="$cache/downloads/$file"
    if [ ! -f "$target" ] || ! echo "${sha256[$file]}  $target" | sha256sum --check --status; then
      curl --fail --silent --show-error --location -o "$target.part" "$pool/$file"
      mv "$target.part" "$target"
    fi
    if ! echo "${sha256[$file]}  $target" | sha256sum --check --status; then
      echo "fetch_$name: error: $target does not have the pinned SHA-256 ${sha256[$file]}" >&2
      rm -f "$target"
      return 1
    fi
  done
  local work
  work=$(mktemp -d "$cache/unpack.XXXXXX")
  # The EXIT trap outlives the function: it removes the scratch folder however the script ends.
  trap "rm -rf '$work'" EXIT
  tar -xf "$cache/downloads/$orig" -C "$work"
  tar -xJf "$cache/downloads/$debian" -C "$work/$unpacked"
  local patch _
  if [ -f "$work/$unpacked/debian/patches/series" ]; then
    while read -r patch _; do
      case "$patch" in '' | '#'*) continue ;; esac
      patch --quiet -p1 -d "$work/$unpacked" < "$work/$unpacked/debian/patches/$patch"
    done < "$work/$unpacked/debian/patches/series"
  fi
  touch "$work/$unpacked/.imbrt-complete"
  rm -rf "$source_dir"
  mv "$work/$unpacked" "$source_dir"
  exec {lock_fd}>&-
  echo "$source_dir"
}
