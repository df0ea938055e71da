#!/usr/bin/env bash
# The same small sweep (2 variants × 2 seeds × 5 episodes) through the local
# backend and through a real Slurm (sbatch, job array, squeue): the run folders
# must be equal bit for bit, except train.log (it names the attempt folder);
# then a task requeued mid-training must re-run cleanly to the same folder.
# Needs a running cluster: `scripts/slurm-local.sh start`, or run everything with
# `scripts/slurm-local.sh test BUILD_DIR`. Without one it skips (exit 77), unless
# IMB_REQUIRE_SLURM is set. Usage: slurm_sweep_test.sh path/to/imb
set -euo pipefail
imb=${1:?usage: slurm_sweep_test.sh IMB}

if ! command -v sbatch >/dev/null 2>&1 || ! sinfo -h >/dev/null 2>&1; then
  if [ -n "${IMB_REQUIRE_SLURM:-}" ]; then
    echo "FAIL: no Slurm cluster reachable (sbatch/sinfo)"
    exit 1
  fi
  echo "skipped: no Slurm cluster reachable; start one with scripts/slurm-local.sh start"
  exit 77
fi

root=$(mktemp -d /tmp/imb-slurm-test.XXXXXX)
[ -n "${IMB_KEEP_TEST_DIRS:-}" ] || trap 'rm -rf "$root"' EXIT
dir="$root/it's a \"sweep\" \$HOME"  # a space, quotes and a $ reach sbatch and the job script as they are
runs=(ddpg-s1 imb-s1 ddpg-s2 imb-s2)
common=(--variants ddpg,imb --seeds 1,2 --episodes 5 --set run.record_wall_time=false)

"$imb" sweep "${common[@]}" --out "$dir/local" --jobs 2 --no-report
"$imb" sweep "${common[@]}" --out "$dir/slurm" --backend slurm --wait --poll 1 --time 00:10:00

status=$("$imb" sweep --status "$dir/slurm")
echo "$status"
grep -q "4 runs: 4 done" <<<"$status" || { echo "FAIL: --status does not say 4 done"; exit 1; }
[ -f "$dir/slurm/report.md" ] || { echo "FAIL: no report.md after --wait"; exit 1; }

list_runs() { (cd "$1" && find . -mindepth 1 -maxdepth 1 -type d ! -name '.slurm' | sort); }
[ "$(list_runs "$dir/local")" = "$(list_runs "$dir/slurm")" ] ||
  { echo "FAIL: different folders:"; list_runs "$dir/local"; list_runs "$dir/slurm"; exit 1; }

compared=0
for run in "${runs[@]}"; do
  files=$(cd "$dir/local/$run" && find . -type f ! -name train.log | sort)
  other=$(cd "$dir/slurm/$run" && find . -type f ! -name train.log | sort)
  [ "$files" = "$other" ] || { echo "FAIL: $run: different files: $files vs $other"; exit 1; }
  for f in episodes.csv summary.json config.toml final.imb best.imb; do
    grep -qx "./$f" <<<"$files" || { echo "FAIL: $run: no $f"; exit 1; }
  done
  while read -r f; do
    cmp "$dir/local/$run/$f" "$dir/slurm/$run/$f" || { echo "FAIL: $run/$f differs"; exit 1; }
    compared=$((compared + 1))
  done <<<"$files"
done
echo "PASS: $compared files in ${#runs[@]} run folders equal on the local and the Slurm backend"

# Preemption: requeue the array task while it trains. The re-run must start clean
# (its stale attempt removed) and leave the same folder as an uninterrupted run.
one=(--variants ddpg --seeds 3 --episodes 10 --set run.record_wall_time=false --no-report)
"$imb" sweep "${one[@]}" --out "$dir/requeue" --backend slurm --wait --poll 1 >"$root/requeue.log" 2>&1 &
waiter=$!
for _ in $(seq 1 300); do
  # imb train writes in its staging folder until the run has finished (docs/trainer.md).
  [ -n "$(find "$dir/requeue" -maxdepth 3 -path '*/.partial-ddpg-s3-*/.staging-*/episodes.csv' 2>/dev/null)" ] && break
  sleep 0.1
done
job=$(grep -o 'submitted Slurm job [0-9]*' "$root/requeue.log" | grep -o '[0-9]*$')
[ -n "$job" ] || { echo "FAIL: no job id"; cat "$root/requeue.log"; exit 1; }
scontrol requeue "${job}_0"
# A requeued job is held back for ~2 minutes (its begin time); once it is pending again, start it now.
for _ in $(seq 1 100); do
  [ "$(squeue -h -r -j "$job" -o %t 2>/dev/null)" = PD ] && break
  sleep 0.1
done
scontrol update JobId="${job}_0" StartTime=now
wait $waiter || { echo "FAIL: the requeued sweep failed"; cat "$root/requeue.log"; exit 1; }
scontrol show job "${job}_0" | grep -q 'Restarts=1' || { echo "FAIL: the task was not requeued"; exit 1; }
"$imb" sweep "${one[@]}" --out "$dir/requeue-local"
[ -z "$(find "$dir/requeue" -maxdepth 1 -name '.partial-*')" ] || { echo "FAIL: an attempt folder is left"; exit 1; }
while read -r f; do
  cmp "$dir/requeue-local/ddpg-s3/$f" "$dir/requeue/ddpg-s3/$f" || { echo "FAIL: requeued ddpg-s3/$f differs"; exit 1; }
done < <(cd "$dir/requeue-local/ddpg-s3" && find . -type f ! -name train.log)
echo "PASS: a task requeued while training re-ran cleanly to the same folder"
