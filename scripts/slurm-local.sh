#!/usr/bin/env bash
# A real single-node Slurm cluster in a folder, for tests and for trying `strata batch --slurm`:
#   bash scripts/slurm-local.sh start DIR   # prints `export SLURM_CONF=DIR/slurm.conf`
#   bash scripts/slurm-local.sh stop DIR    # stops the daemons by their pid files
# Everything (configuration, munge key and socket, state, spool, logs) lives under DIR, so
# several clusters can run side by side and nothing on the machine is changed. The daemons run
# as root (SlurmUser/SlurmdUser=root, no accounting daemon: there is no sacct). The packages come
# from scripts/setup.sh (slurmctld slurmd slurm-client munge).
set -euo pipefail

usage() {
  echo "usage: $0 start|stop DIR" >&2
  exit 2
}
[ $# -eq 2 ] || usage
cmd=$1
dir=$(mkdir -p "$2" && cd "$2" && pwd)

stop_pidfile() {
  local f=$1
  [ -s "$f" ] || return 0
  local pid
  pid=$(cat "$f")
  if kill -0 "$pid" 2>/dev/null; then
    kill "$pid" 2>/dev/null || true
    for _ in $(seq 50); do
      kill -0 "$pid" 2>/dev/null || break
      sleep 0.1
    done
    kill -9 "$pid" 2>/dev/null || true
  fi
  rm -f "$f"
}

# A TCP port nobody listens on now (the two daemons need one each).
free_port() {
  local used p
  used=$(ss -Htan 2>/dev/null | awk '{print $4}' | sed 's/.*://' | sort -u)
  for _ in $(seq 200); do
    p=$((20000 + RANDOM % 20000))
    grep -qx "$p" <<<"$used" || { echo "$p"; return; }
  done
  echo "slurm-local: no free port found" >&2
  exit 1
}

case "$cmd" in
  stop)
    stop_pidfile "$dir/slurmd.pid"
    stop_pidfile "$dir/slurmctld.pid"
    stop_pidfile "$dir/munge/munged.pid"
    ;;
  start)
    for b in slurmctld slurmd sbatch squeue munged mungekey; do
      command -v "$b" >/dev/null || {
        echo "slurm-local: '$b' is missing: run scripts/setup.sh (slurmctld slurmd slurm-client munge)" >&2
        exit 1
      }
    done
    mkdir -p "$dir/state" "$dir/spool" "$dir/log" "$dir/munge"
    # munged insists on a socket folder others may not write to, and a key only root reads.
    chmod 0755 "$dir" "$dir/munge"
    chmod 0700 "$dir/state" "$dir/spool"
    [ -s "$dir/munge/munge.key" ] || mungekey --create --keyfile="$dir/munge/munge.key" >/dev/null
    chmod 0600 "$dir/munge/munge.key"
    socket="$dir/munge/munge.socket"
    munged --key-file="$dir/munge/munge.key" --socket="$socket" \
      --pid-file="$dir/munge/munged.pid" --log-file="$dir/log/munged.log" \
      --seed-file="$dir/munge/munged.seed" --force
    # The node must not claim more than the machine has, or slurmctld marks it invalid.
    cpus=$(nproc)
    mem=$(awk '/MemTotal/ {print int($2 / 1024)}' /proc/meminfo)
    cat >"$dir/slurm.conf" <<EOF
ClusterName=strata-local
SlurmctldHost=localhost
SlurmctldPort=$(free_port)
SlurmdPort=$(free_port)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$socket
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SwitchType=switch/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
SlurmctldTimeout=30
SlurmdTimeout=30
KillWait=5
MinJobAge=30
NodeName=localhost CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=local Nodes=localhost Default=YES MaxTime=INFINITE State=UP OverSubscribe=FORCE:4
EOF
    export SLURM_CONF="$dir/slurm.conf"
    slurmctld -c
    slurmd -N localhost
    # Idle within a second or two here; allow more on a loaded machine.
    for _ in $(seq 300); do
      state=$(sinfo -h -N -o '%T' 2>/dev/null | head -1 || true)
      [ "$state" = "idle" ] && break
      sleep 0.1
    done
    if [ "$state" != "idle" ]; then
      echo "slurm-local: the node did not become idle (state '$state'); logs in $dir/log" >&2
      exit 1
    fi
    echo "export SLURM_CONF=$dir/slurm.conf"
    ;;
  *) usage ;;
esac
