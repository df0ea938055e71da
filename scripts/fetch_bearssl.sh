#!/usr/bin/env bash
# Fetches BearSSL's Debian 12 source package (what Debian's libbearssl-dev
# 0.6 is built from), checked by scripts/fetch_debian_source.sh, and prints
# the unpacked source folder. Only for the ECDSA P-256 size comparison
# (scripts/bearssl_size_test.sh, docs/security.md); the product verifies with
# libsodium.
#   scripts/fetch_bearssl.sh          prints the source folder
set -euo pipefail
. "$(dirname "$0")/fetch_debian_source.sh"
debian_version=0.6+dfsg.1-3
fetch_debian_source bearssl http://deb.debian.org/debian/pool/main/b/bearssl \
  bearssl-0.6 "bearssl-$debian_version" \
  "bearssl_0.6+dfsg.1.orig.tar.xz" 102a625bd8f6155260867a50c508df8d8c3f796985dd744df1a68e5cd1a79004 \
  "bearssl_${debian_version}.debian.tar.xz" 051264300dffd810e7ea08f8210d3f9f61773dcd322086c0cbd02bee8d1f73df
