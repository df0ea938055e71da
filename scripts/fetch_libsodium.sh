#!/usr/bin/env bash
# Fetches libsodium's Debian 12 source package (the version Debian's
# libsodium-dev is built from, security update included) from Debian's
# archive into a cache folder outside the source tree, checks every file
# against the SHA-256 pinned here (the same sums the .dsc lists), applies
# Debian's patches and prints the unpacked source folder. The firmware build
# compiles the few files Ed25519 verification needs (cmake/libsodium_verify.cmake).
# Idempotent: a complete unpacked copy is reused.
#   scripts/fetch_libsodium.sh          prints the source folder
# Cache: $IMB_CACHE_DIR, else ${XDG_CACHE_HOME:-$HOME/.cache}/imbrt.
set -euo pipefail
version=1.0.18
debian_version=1.0.18-1+deb12u1
pool=http://deb.debian.org/debian/pool/main/libs/libsodium
declare -A sha256=(
  [libsodium_${version}.orig.tar.gz]=d59323c6b712a1519a5daf710b68f5e7fde57040845ffec53850911f10a5d4f4
  [libsodium_${debian_version}.debian.tar.xz]=f410474e46346b06b162defa05b1be26906aeed6cf309e3d4ebe30b4d1350733
)
cache=${IMB_CACHE_DIR:-${XDG_CACHE_HOME:-$HOME/.cache}/imbrt}
source_dir="$cache/libsodium-$debian_version"
if [ -f "$source_dir/.imbrt-complete" ]; then
  echo "$source_dir"
  exit 0
fi
mkdir -p "$cache/downloads"
for file in "${!sha256[@]}"; do
  target="$cache/downloads/$file"
  if [ ! -f "$target" ] || ! echo "${sha256[$file]}  $target" | sha256sum --check --status; then
    curl --fail --silent --show-error --location -o "$target.part" "$pool/$file"
    mv "$target.part" "$target"
  fi
  if ! echo "${sha256[$file]}  $target" | sha256sum --check --status; then
    echo "fetch_libsodium: error: $target does not have the pinned SHA-256 ${sha256[$file]}" >&2
    rm -f "$target"
    exit 1
  fi
done
work=$(mktemp -d "$cache/unpack.XXXXXX")
trap 'rm -rf "$work"' EXIT
tar -xzf "$cache/downloads/libsodium_${version}.orig.tar.gz" -C "$work"
tar -xJf "$cache/downloads/libsodium_${debian_version}.debian.tar.xz" -C "$work/libsodium-$version"
if [ -f "$work/libsodium-$version/debian/patches/series" ]; then
  while read -r patch _; do
    case "$patch" in ''|'#'*) continue ;; esac
    patch --quiet -p1 -d "$work/libsodium-$version" < "$work/libsodium-$version/debian/patches/$patch"
  done < "$work/libsodium-$version/debian/patches/series"
fi
touch "$work/libsodium-$version/.imbrt-complete"
rm -rf "$source_dir"
mv "$work/libsodium-$version" "$source_dir"
echo "$source_dir"
