#!/usr/bin/env bash
# The cost of a signed deploy (docs/security.md): instructions of the
# signature check and of the device's whole deploy work on the Cortex-M4F
# (fw_bench_verify under QEMU -icount), and the bytes of a signed deploy of
# the trained float blob BLOB (37 KB for the committed one) over the link
# (imb deploy to a release fw_link_loop built with BLOB), written to
# bench/results/deploy.{md,csv}.
#   scripts/bench_deploy.sh PATH_TO_HOST_IMB BLOB
# -icount shift=4: one instruction = 16 ns of virtual time; SysTick ticks at
# 25 MHz (40 ns), so instructions = ticks * 40 / 16 (up to 42 M per reading).
# The key is a throwaway one, made in a temporary folder and removed.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
imb=$(realpath "${1:?usage: scripts/bench_deploy.sh PATH_TO_HOST_IMB BLOB}")
blob=$(realpath "${2:?usage: scripts/bench_deploy.sh PATH_TO_HOST_IMB BLOB}")
build="$root/build/m4-deploy-bench"  # its own: the throwaway key it is configured with is gone after the run
keys=$(mktemp -d)
trap 'rm -rf "$keys"' EXIT
"$imb" key new "$keys/bench.key" >/dev/null
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_TOOLCHAIN_FILE="$root/toolchains/arm-none-eabi-cortex-m4.cmake" \
  -DEigen3_DIR=/usr/share/eigen3/cmake -DIMBRT_HOST_IMB="$imb" -DIMBRT_TRAINED_BLOB="$blob" \
  -DIMBRT_DEPLOY_PUBLIC_KEY="$keys/bench.key.pub" \
  -DIMBRT_DEPLOY_DEVELOPMENT=OFF >/dev/null
cmake --build "$build" --target fw_bench_verify fw_link_loop >/dev/null
shift=4
readings=$(qemu-system-arm -M mps2-an386 -cpu cortex-m4 -icount shift=$shift -display none -monitor none -serial none \
  -chardev stdio,id=semi -semihosting-config enable=on,target=native,chardev=semi \
  -kernel "$build/bin/fw_bench_verify.elf")
instructions() { echo "$readings" | awk -F, -v n="$1" -v s=$shift '$1 == "baseline" { b = $2 } $1 == n { printf "%.0f", ($2 - b) * 40 / 2^s }'; }
"$imb" blob sign "$blob" "$keys/signed.imb" --key "$keys/bench.key" --security-version 1 >/dev/null
deploy=$("$imb" deploy --target mps2-an386 --firmware "$build/bin/fw_link_loop.elf" --key "$keys/bench.key.pub" \
  --steps 60 "$keys/signed.imb" 2>/dev/null)
echo "$deploy" | grep -q "switched" || { echo "bench_deploy: the signed deploy was not accepted:" >&2; echo "$deploy" >&2; exit 1; }
frames=$(echo "$deploy" | sed -n 's/^ *\([0-9]*\) frames.*/\1/p')
down=$(echo "$deploy" | sed -n 's/.* \([0-9]*\) bytes down.*/\1/p')
flash=$(python3 "$root/scripts/flash_budget.py" "$build/bin/fw_link_loop.elf" --max 1000000 | sed -n 's/.*: \([0-9]*\) B without.*/\1/p')
# Stop and wait: each frame's ACK comes back before the next frame goes (ACK: 8 + 8 + 4 bytes, COBS and delimiters: 23 on the wire).
awk -v down="$down" -v frames="$frames" -v sha="$(instructions sha512_blob)" -v ed="$(instructions ed25519_verify_manifest)" \
    -v check="$(instructions check_image)" -v dep="$(instructions deploy_first)" -v flash="$flash" \
    -v blob_bytes="$(stat -c %s "$blob")" -v blob_name="${blob#"$root"/}" -v commit="$(git -C "$root" rev-parse --short HEAD)" \
    -v cpu="$(lscpu | sed -n 's/^Model name: *//p')" -v out="$root/bench/results" 'BEGIN {
  up = frames * 23
  link_s = (down + up) * 10 / 115200
  csv = out "/deploy.csv"; md = out "/deploy.md"
  print "quantity,value,unit" > csv
  printf "blob_bytes,%d,bytes\nsigned_image_bytes,%d,bytes\nframes,%d,frames\nwire_bytes_down,%d,bytes\nwire_bytes_up_acks,%d,bytes\n", blob_bytes, blob_bytes + 176, frames, down, up >> csv
  printf "link_time_115200,%.2f,s\nsha512_of_blob,%d,instructions\ned25519_verify_of_manifest,%d,instructions\ncheck_image,%d,instructions\ndevice_deploy_work,%d,instructions\n", link_s, sha, ed, check, dep >> csv
  printf "deploy_time_at_48MHz_one_instruction_per_cycle,%.2f,s\nfw_link_loop_flash_without_weights,%d,bytes\n", link_s + dep / 48e6, flash >> csv
  print "# Signed deploy cost (Cortex-M4F, mps2-an386 under QEMU)" > md
  print "" >> md
  printf "Command: `scripts/bench_deploy.sh build/host/bin/imb %s`; commit %s; host CPU %s.\n", blob_name, commit, cpu >> md
  print "Instructions are counted by QEMU -icount (exact, repeatable), not cycles: on silicon UMULL/UMLAL and" >> md
  print "flash wait states make cycles >= instructions. Link time is computed from the bytes at 115,200 baud 8N1." >> md
  print "" >> md
  print "| quantity | value |" >> md
  print "|---|---:|" >> md
  printf "| trained float blob | %d B (signed image %d B: + 176 B manifest) |\n", blob_bytes, blob_bytes + 176 >> md
  printf "| SHA-512 of the blob (libsodium) | %d instructions |\n", sha >> md
  printf "| Ed25519 verification of the manifest (libsodium ref10) | %d instructions |\n", ed >> md
  printf "| whole signature check (`check_image`) | %d instructions |\n", check >> md
  printf "| device work of a whole signed deploy (BEGIN, %d chunks, COMMIT with the check; UART aside) | %d instructions |\n", frames - 2, dep >> md
  printf "| link: %d frames, %d B down + %d B of ACKs up (stop and wait) | %.2f s at 115,200 baud |\n", frames, down, up, link_s >> md
  printf "| **whole signed deploy**, device at 48 MHz and one instruction a cycle | **%.2f s** (goal <= 6 s) |\n", link_s + dep / 48e6 >> md
  printf "| fw_link_loop flash without weights or harness, verification included | %d B (goal 24,576 B: not met, docs/security.md) |\n", flash >> md
}'
echo "bench_deploy: wrote bench/results/deploy.md and deploy.csv"
