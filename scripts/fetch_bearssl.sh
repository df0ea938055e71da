#!/usr/bin/env bash
# Fetches BearSSL's Debian 12 source package (what Debian's libbearssl-dev
# 0.6 is built from) from Debian's archive into a cache folder outside the
# source tree, checks every file against the SHA-256 pinned here (the sums
# the .dsc lists) and prints the unpacked source folder. Only for the
# ECDSA P-256 size comparison (scripts/bearssl_size_test.sh,
# docs/security.md); the product verifies with libsodium. Debian carries no
# patches for it. Idempotent: a complete unpacked copy is reused.
#   scripts/fetch_bearssl.sh          prints the source folder
# Cache: $IMB_CACHE_DIR, else ${XDG_CACHE_HOME:-$HOME/.cache}/imbrt.
set -euo pipefail
upstream=0.6+dfsg.1
debian_version=0.6+dfsg.1-3
pool=http://deb.debian.org/debian/pool/main/b/bearssl
declare -A sha256=(
  [bearssl_${upstream}.orig.tar.xz]=102a625bd8f6155260867a50c508df8d8c3f796985dd744df1a68e5cd1a79004
  [bearssl_${debian_version}.debian.tar.xz]=051264300dffd810e7ea08f8210d3f9f61773dcd322086c0cbd02bee8d1f73df
)
cache=${IMB_CACHE_DIR:-${XDG_CACHE_HOME:-$HOME/.cache}/imbrt}
source_dir="$cache/bearssl-$debian_version"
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
    echo "fetch_bearssl: error: $target does not have the pinned SHA-256 ${sha256[$file]}" >&2
    rm -f "$target"
    exit 1
  fi
done
work=$(mktemp -d "$cache/unpack.XXXXXX")
trap 'rm -rf "$work"' EXIT
tar -xJf "$cache/downloads/bearssl_${upstream}.orig.tar.xz" -C "$work"
tar -xJf "$cache/downloads/bearssl_${debian_version}.debian.tar.xz" -C "$work/bearssl-0.6"
if [ -f "$work/bearssl-0.6/debian/patches/series" ]; then
  echo "fetch_bearssl: error: Debian now patches BearSSL; apply the series here" >&2
  exit 1
fi
touch "$work/bearssl-0.6/.imbrt-complete"
rm -rf "$source_dir"
mv "$work/bearssl-0.6" "$source_dir"
echo "$source_dir"
