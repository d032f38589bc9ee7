#!/usr/bin/env bash
# A one-node Slurm cluster on this machine, for tests: `start DIR` writes
# DIR/slurm.conf, starts munged (unless one works already), slurmctld and
# slurmd with all their state under DIR, and waits for the node; `stop DIR`
# cancels what is left and stops what start started (by pid, never by name).
# Clients need SLURM_CONF=DIR/slurm.conf. Needs root and `make slurm-setup`.
set -euo pipefail

cmd=${1:-}
dir=${2:-}
if [ -z "$cmd" ] || [ -z "$dir" ]; then
  echo "usage: $0 start|stop DIR" >&2
  exit 2
fi
mkdir -p "$dir"
dir=$(cd "$dir" && pwd)
conf="$dir/slurm.conf"

alive() { # a pid that is running and not a zombie
  local pid=$1
  kill -0 "$pid" 2>/dev/null || return 1
  local state
  state=$(sed -e 's/^.*) //' "/proc/$pid/stat" 2>/dev/null | cut -d' ' -f1)
  [ -n "$state" ] && [ "$state" != Z ]
}

stop_pidfile() {
  local f=$1
  [ -f "$f" ] || return 0
  local pid
  pid=$(cat "$f")
  if alive "$pid"; then
    kill "$pid" 2>/dev/null || true
    for _ in $(seq 50); do alive "$pid" || break; sleep 0.1; done
    alive "$pid" && kill -9 "$pid" 2>/dev/null || true
  fi
  rm -f "$f"
}

case "$cmd" in
start)
  for b in slurmctld slurmd sbatch squeue sinfo munged munge unmunge; do
    command -v "$b" >/dev/null || { echo "$b is missing: run make slurm-setup" >&2; exit 1; }
  done
  mkdir -p "$dir/state" "$dir/spool"
  if ! (munge -n | unmunge) >/dev/null 2>&1; then
    mkdir -p /run/munge && chown munge:munge /run/munge && chmod 0755 /run/munge
    runuser -u munge -- /usr/sbin/munged
    for _ in $(seq 50); do (munge -n | unmunge) >/dev/null 2>&1 && break; sleep 0.1; done
    pgrep -u munge -n munged > "$dir/munged.pid"
  fi
  host=$(hostname -s)
  node=$(slurmd -C | head -1)
  mem=$(echo "$node" | sed -n 's/.*RealMemory=\([0-9]*\).*/\1/p')
  node=$(echo "$node" | sed "s/RealMemory=[0-9]*/RealMemory=$((mem * 9 / 10))/")
  cat > "$conf" <<CONF
ClusterName=focusnbv
SlurmctldHost=$host(127.0.0.1)
SlurmUser=root
AuthType=auth/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
MpiDefault=none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/filetxt
JobCompLoc=$dir/jobcomp.txt
MinJobAge=3600
ReturnToService=2
$node NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
  slurmctld -f "$conf"
  slurmd -f "$conf"
  for _ in $(seq 100); do
    if SLURM_CONF=$conf sinfo -h -o %T 2>/dev/null | grep -q idle; then
      echo "slurm: node $host idle (SLURM_CONF=$conf)"
      exit 0
    fi
    sleep 0.1
  done
  echo "slurm: the node did not come up; see $dir/slurmctld.log and $dir/slurmd.log" >&2
  exit 1
  ;;
stop)
  if [ -f "$conf" ]; then
    ids=$(SLURM_CONF=$conf squeue -h -o %i 2>/dev/null || true)
    [ -n "$ids" ] && SLURM_CONF=$conf scancel $ids 2>/dev/null || true
    for _ in $(seq 100); do pgrep -x slurmstepd >/dev/null || break; sleep 0.1; done
  fi
  stop_pidfile "$dir/slurmd.pid"
  stop_pidfile "$dir/slurmctld.pid"
  stop_pidfile "$dir/munged.pid"
  ;;
*)
  echo "usage: $0 start|stop DIR" >&2
  exit 2
  ;;
esac
