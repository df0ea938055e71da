# Phase timings for a job's progress output (sourced by scripts/main.sh):
#   phase "what"     ends the running phase (prints its times) and starts the next
#   phase_summary    ends the last phase and prints every phase's times
#   background NAME LOG CMD...   runs CMD in the background, its output into LOG
#   await NAME       waits for it (its exit status), prints its own times; if it failed, its log
# Wall time, and CPU time (user + sys) of the phase's finished child
# processes: on a shared, loaded machine the CPU time is the steadier figure.
_phase_name='' _phase_wall0=0 _phase_cpu0=0 _phase_rows=() _phase_times=$(mktemp)
trap 'rm -f "$_phase_times"' EXIT

_children_cpu() {  # sets _cpu: user + sys seconds of the shell's reaped children (bash's `times`, line 2)
  times >"$_phase_times"  # called directly, never in $(...): a subshell would count only its own children
  _cpu=$(awk 'NR == 2 { t = 0; for (i = 1; i <= 2; i++) { split($i, p, "m"); sub(/s$/, "", p[2]); t += p[1] * 60 + p[2] }
                        printf "%.1f", t }' "$_phase_times")
}

_phase_end() {
  [ -n "$_phase_name" ] || return 0
  local wall cpu
  wall=$(awk -v a="$_phase_wall0" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }')
  _children_cpu
  cpu=$(awk -v a="$_phase_cpu0" -v b="$_cpu" 'BEGIN { printf "%.1f", b - a }')
  printf -- '-- phase took %s s wall, %s s CPU: %s\n' "$wall" "$cpu" "$_phase_name"
  _phase_rows+=("$(printf '%8s %8s  %s' "$wall" "$cpu" "$_phase_name")")
  _phase_name=''
}

phase() {
  _phase_end
  _phase_name="$*"
  _phase_wall0=$(date +%s.%N)
  _children_cpu
  _phase_cpu0=$_cpu
  printf '\n== [%s] %s\n' "$(date +%H:%M:%S)" "$*"
}

declare -A _bg_pid _bg_log
background() {
  local name=$1 log=$2
  shift 2
  ( TIMEFORMAT="%R s wall, %U s user + %S s sys CPU"; time "$@" ) >"$log" 2>&1 &
  _bg_pid[$name]=$!
  _bg_log[$name]=$log
  printf '(%s: in the background, output in %s)\n' "$name" "$log"
}

await() {
  local name=$1 rc=0
  wait "${_bg_pid[$name]}" || rc=$?
  printf -- '-- background job %s took %s\n' "$name" "$(tail -n 1 "${_bg_log[$name]}")"
  _phase_rows+=("$(tail -n 1 "${_bg_log[$name]}" | awk -v n="$name" '{ printf "%8s %8.1f  (background: %s, its CPU also in the phase that waited for it)", "(" $1 ")", $4 + $8, n }')")
  if [ $rc != 0 ]; then
    cat "${_bg_log[$name]}" >&2
    echo "FAILED: $name (exit $rc; log ${_bg_log[$name]})" >&2
  fi
  return $rc
}

phase_summary() {
  _phase_end
  local total_wall total_cpu
  printf '\nPhase times (wall s, CPU s = user + sys of the phase'"'"'s processes):\n'
  printf '%s\n' "${_phase_rows[@]}"
  total_wall=$(printf '%s\n' "${_phase_rows[@]}" | awk '$1 !~ /^\(/ { w += $1; c += $2 } END { printf "%8.1f %8.1f", w, c }')
  printf '%s  total\n' "$total_wall"
}
