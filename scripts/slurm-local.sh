#!/usr/bin/env bash
# A real one-node Slurm cluster on this machine, for the `imb sweep --backend slurm` test.
#   scripts/slurm-local.sh start             install slurm-wlm + munge when missing, write a one-node
#                                            slurm.conf, start munged, slurmctld, slurmd, wait for idle
#   scripts/slurm-local.sh stop              stop the daemons this script started (by their pid files)
#   scripts/slurm-local.sh status            sinfo
#   scripts/slurm-local.sh test BUILD_DIR    start, run the ctest label "slurm" in BUILD_DIR (required
#                                            to run, not skipped), stop
# Root on Debian 12 (slurm-wlm 22.05). State, spool, logs and pid files live under $IMB_SLURM_STATE
# (default /var/spool/imb-slurm). /etc/slurm/slurm.conf is written only if absent or written by us.
set -euo pipefail

state=${IMB_SLURM_STATE:-/var/spool/imb-slurm}
conf=/etc/slurm/slurm.conf
marker="# written by imbrt scripts/slurm-local.sh"
node=$(hostname -s)

log() { echo "slurm-local: $*" >&2; }

install_missing() {
  local missing=()
  for p in slurm-wlm munge; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return
  log "installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  # The package scripts try to start the daemons; we start them ourselves, with our config.
  local own_policy=0
  if [ ! -e /usr/sbin/policy-rc.d ]; then
    printf '#!/bin/sh\nexit 101\n' > /usr/sbin/policy-rc.d
    chmod +x /usr/sbin/policy-rc.d
    own_policy=1
  fi
  local rc=0
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null || rc=$?
  [ $own_policy -eq 1 ] && rm -f /usr/sbin/policy-rc.d
  [ $rc -eq 0 ] || exit $rc
}

# All of the node's memory but a margin for the system, in MB.
real_memory_mb() {
  local kb
  kb=$(awk '/^MemTotal:/ {print $2}' /proc/meminfo)
  echo $(( kb / 1024 - 1024 > 512 ? kb / 1024 - 1024 : 512 ))
}

write_conf() {
  if [ -f "$conf" ] && ! grep -qF "$marker" "$conf"; then
    log "$conf exists and was not written by this script; leaving it alone"
    return
  fi
  mkdir -p /etc/slurm "$state/ctld" "$state/d"
  cat > "$conf.tmp" <<EOF
$marker
ClusterName=imblocal
SlurmctldHost=$node(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
StateSaveLocation=$state/ctld
SlurmdSpoolDir=$state/d
SlurmctldPidFile=$state/slurmctld.pid
SlurmdPidFile=$state/slurmd.pid
SlurmctldLogFile=$state/slurmctld.log
SlurmdLogFile=$state/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
ReturnToService=2
SlurmdTimeout=30
InactiveLimit=0
KillWait=5
NodeName=$node NodeAddr=127.0.0.1 CPUs=2 RealMemory=$(real_memory_mb) State=UNKNOWN
PartitionName=debug Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
  mv "$conf.tmp" "$conf"
}

# The daemon named by pid file $1 is running (the file may vanish as it stops).
pid_alive() {
  local pid
  pid=$(cat "$1" 2>/dev/null) && [ -n "$pid" ] && kill -0 "$pid" 2>/dev/null
}

start_munge() {
  if pid_alive /run/munge/munged.pid; then return; fi
  if [ ! -f /etc/munge/munge.key ]; then
    mungekey --create --keyfile=/etc/munge/munge.key 2>/dev/null ||
      dd if=/dev/urandom bs=1 count=1024 of=/etc/munge/munge.key status=none
    chown munge:munge /etc/munge/munge.key
    chmod 400 /etc/munge/munge.key
  fi
  mkdir -p /run/munge /var/log/munge /var/lib/munge
  chown munge:munge /run/munge /var/log/munge /var/lib/munge
  runuser -u munge -- /usr/sbin/munged
}

wait_for_idle() {
  local t
  for t in $(seq 1 60); do
    case "$(sinfo -h -N -n "$node" -o %t 2>/dev/null || true)" in
      idle*) log "node $node idle after ${t}s"; return ;;
      down*|drain*) scontrol update nodename="$node" state=resume 2>/dev/null || true ;;
    esac
    sleep 1
  done
  log "node $node not idle after 60 s; see $state/slurmctld.log and $state/slurmd.log"
  sinfo -N -l >&2 || true
  exit 1
}

start() {
  install_missing
  write_conf
  start_munge
  pid_alive "$state/slurmctld.pid" || /usr/sbin/slurmctld
  pid_alive "$state/slurmd.pid" || /usr/sbin/slurmd
  wait_for_idle
}

stop_pid_file() {
  local file=$1 name=$2 t
  pid_alive "$file" || return 0
  kill -TERM "$(cat "$file" 2>/dev/null)" 2>/dev/null || return 0
  for t in $(seq 1 20); do pid_alive "$file" || return 0; sleep 0.5; done
  log "$name did not stop within 10 s"
  return 1
}

stop() {
  stop_pid_file "$state/slurmd.pid" slurmd
  stop_pid_file "$state/slurmctld.pid" slurmctld
  stop_pid_file /run/munge/munged.pid munged
}

run_test() {
  local build=${1:?usage: slurm-local.sh test BUILD_DIR}
  start
  local rc=0
  IMB_REQUIRE_SLURM=1 ctest --test-dir "$build" -L slurm --output-on-failure || rc=$?
  stop
  return $rc
}

case "${1:-}" in
  start) start ;;
  stop) stop ;;
  status) sinfo -N -l ;;
  test) run_test "${2:-}" ;;
  *) echo "usage: $0 start|stop|status|test BUILD_DIR" >&2; exit 2 ;;
esac
