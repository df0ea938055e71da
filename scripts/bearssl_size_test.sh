#!/usr/bin/env bash
# The ECDSA P-256 alternative to the firmware's Ed25519 verifier, measured
# (docs/security.md, code budget): builds targets/mps2/size_test_bearssl_p256.cpp
# for the Cortex-M4F with Debian's BearSSL 0.6 sources (scripts/fetch_bearssl.sh)
# at -Os, -ffunction-sections and --gc-sections, as libsodium is built for
# fw_link_loop; prints BearSSL's flash bytes (from the link map) and the
# instructions of SHA-256 over 37,868 B and of one verification (QEMU -icount),
# as CSV lines. The test key and signature are throwaway ones made here.
#   scripts/bearssl_size_test.sh [BUILD_DIR]   (default build/bearssl-size)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=$(realpath -m "${1:-$root/build/bearssl-size}")
src=$(bash "$root/scripts/fetch_bearssl.sh")
mkdir -p "$out/obj"
mcu=(-mcpu=cortex-m4 -mfpu=fpv4-sp-d16 -mfloat-abi=hard -mthumb --specs=nano.specs -ffunction-sections -fdata-sections)
python3 - "$out/p256_vector.h" <<'PY'
import os, sys
from cryptography.hazmat.primitives import hashes, serialization
from cryptography.hazmat.primitives.asymmetric import ec
from cryptography.hazmat.primitives.asymmetric.utils import decode_dss_signature
key = ec.generate_private_key(ec.SECP256R1())
message = os.urandom(176)  # the signed manifest's size
r, s = decode_dss_signature(key.sign(message, ec.ECDSA(hashes.SHA256())))
public = key.public_key().public_bytes(serialization.Encoding.X962, serialization.PublicFormat.UncompressedPoint)
c = lambda b: ", ".join(str(x) for x in b)
with open(sys.argv[1], "w") as f:
    f.write(f"const unsigned char kPublicKey[] = {{{c(public)}}};\n")
    f.write(f"const unsigned char kSignature[] = {{{c(r.to_bytes(32, 'big') + s.to_bytes(32, 'big'))}}};\n")
    f.write(f"const unsigned char kMessage[] = {{{c(message)}}};\n")
PY
# Every BearSSL source into one archive: the link pulls only what verification
# reaches. Rebuilt when the flags (or the sources' folder) change.
flags="$src ${mcu[*]} -Os"
if [ ! -f "$out/libbearssl.a" ] || [ "$(cat "$out/libbearssl.flags" 2>/dev/null)" != "$flags" ]; then
  rm -f "$out/libbearssl.a" "$out"/obj/*.o
  for file in "$src"/src/*/*.c "$src"/src/settings.c; do
    name=$(echo "${file#"$src"/src/}" | tr / _)
    arm-none-eabi-gcc "${mcu[@]}" -Os -w -I"$src/inc" -I"$src/src" -c "$file" -o "$out/obj/${name%.c}.o" &
    while [ "$(jobs -r | wc -l)" -ge 2 ]; do wait -n; done
  done
  wait
  arm-none-eabi-ar rcs "$out/libbearssl.a" "$out"/obj/*.o
  echo "$flags" > "$out/libbearssl.flags"
fi
arm-none-eabi-g++ "${mcu[@]}" -fno-exceptions -fno-rtti -fno-threadsafe-statics -fno-use-cxa-atexit -std=c++20 -O2 \
  -I"$root" -I"$src/inc" -I"$out" -nostartfiles -Wl,--gc-sections -T"$root/targets/mps2/mps2.ld" \
  -Wl,-Map="$out/size_test_bearssl_p256.map" "$root/targets/mps2/size_test_bearssl_p256.cpp" \
  "$root/targets/mps2/startup.cpp" "$out/libbearssl.a" -o "$out/size_test_bearssl_p256.elf"
bearssl_bytes=$(python3 - "$out/size_test_bearssl_p256.map" <<'PY'
import re, sys
lines = open(sys.argv[1]).read().split("\n")
at = next(i for i, l in enumerate(lines) if l.startswith("Linker script and memory map"))
total = 0
for i in range(at, len(lines)):  # input sections: " .text.x 0xADDR 0xSIZE object" (long names wrap a line)
    l = lines[i]
    m = re.match(r"^ \.(text|rodata|data)\S*(\s+0x\S+\s+0x\S+\s+\S+)?\s*$", l)
    if not m:
        continue
    rest = m.group(2) or (lines[i + 1] if i + 1 < len(lines) else "")
    f = rest.split()
    if len(f) >= 3 and "libbearssl.a" in f[2] and int(f[0], 16) < 0x20000000:
        total += int(f[1], 16)
print(total)
PY
)
shift=4
readings=$(qemu-system-arm -M mps2-an386 -cpu cortex-m4 -icount shift=$shift -display none -monitor none -serial none \
  -chardev stdio,id=semi -semihosting-config enable=on,target=native,chardev=semi -kernel "$out/size_test_bearssl_p256.elf")
echo "$readings" | grep -q '^verify,ok$' || { echo "bearssl_size_test: the verification test failed: $readings" >&2; exit 1; }
instructions() { echo "$readings" | awk -F, -v n="$1" -v s=$shift '$1 == "baseline" { b = $2 } $1 == n { printf "%.0f", ($2 - b) * 40 / 2^s }'; }
echo "bearssl_flash_bytes,$bearssl_bytes"
echo "sha256_of_37868_bytes_instructions,$(instructions sha256_blob)"
echo "ecdsa_p256_verify_instructions,$(instructions ecdsa_p256_verify_manifest)"
