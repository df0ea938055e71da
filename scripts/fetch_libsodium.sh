#!/usr/bin/env bash
# Fetches libsodium's Debian 12 source package (the version Debian's
# libsodium-dev is built from, security update included), checked and patched
# by scripts/fetch_debian_source.sh, and prints the unpacked source folder.
# The firmware build compiles the few files Ed25519 verification needs
# (cmake/libsodium_verify.cmake).
#   scripts/fetch_libsodium.sh          prints the source folder
set -euo pipefail
. "$(dirname "$0")/fetch_debian_source.sh"
version=1.0.18
debian_version=1.0.18-1+deb12u1
fetch_debian_source libsodium http://deb.debian.org/debian/pool/main/libs/libsodium \
  "libsodium-$version" "libsodium-$debian_version" \
  "libsodium_${version}.orig.tar.gz" d59323c6b712a1519a5daf710b68f5e7fde57040845ffec53850911f10a5d4f4 \
  "libsodium_${debian_version}.debian.tar.xz" f410474e46346b06b162defa05b1be26906aeed6cf309e3d4ebe30b4d1350733
