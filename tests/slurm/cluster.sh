#!/usr/bin/env bash
# tests/slurm/cluster.sh start|stop DIR — a single-node Slurm cluster living
# in DIR, for the suite's Slurm test: munged on its own socket and key,
# slurmctld and slurmd as root with a generated slurm.conf, no systemd and
# no cgroups (proctrack/linuxproc, task/none). `start` returns when the node
# is idle (or fails after 60 s, printing the daemons' logs); `stop` shuts
# everything down. Clients use SLURM_CONF=DIR/slurm.conf.
set -euo pipefail
cmd=${1:?start or stop}
dir=$(realpath -m "${2:?DIR}")
conf="$dir/slurm.conf"

stop() {
  if [ -f "$conf" ]; then SLURM_CONF="$conf" scontrol shutdown >/dev/null 2>&1 || true; fi
  for i in $(seq 50); do
    alive=0
    for p in "$dir/slurmctld.pid" "$dir/slurmd.pid"; do
      [ -f "$p" ] && kill -0 "$(cat "$p")" 2>/dev/null && alive=1
    done
    [ $alive -eq 0 ] && break
    sleep 0.2
  done
  for p in "$dir/slurmctld.pid" "$dir/slurmd.pid"; do
    [ -f "$p" ] && kill -9 "$(cat "$p")" 2>/dev/null || true
  done
  [ -S "$dir/munge/sock" ] && munged -s --socket="$dir/munge/sock" >/dev/null 2>&1 || true
  [ -f "$dir/munge/munged.pid" ] && kill "$(cat "$dir/munge/munged.pid")" 2>/dev/null || true
  return 0
}

case $cmd in
start)
  [ "$(id -u)" -eq 0 ] || { echo "cluster.sh: slurmd needs root" >&2; exit 77; }
  for b in munged slurmctld slurmd sbatch scontrol sinfo; do
    command -v "$b" >/dev/null || { echo "cluster.sh: $b is not installed (bootstrap.sh installs it)" >&2; exit 77; }
  done
  mkdir -p "$dir/munge" "$dir/state" "$dir/spool" "$dir/log"
  chmod 700 "$dir/munge"
  dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 status=none
  chmod 400 "$dir/munge/munge.key"
  # --force: munged refuses a socket folder under a world-writable /tmp otherwise.
  munged --force --socket="$dir/munge/sock" --key-file="$dir/munge/munge.key" --log-file="$dir/log/munged.log" \
    --pid-file="$dir/munge/munged.pid" --seed-file="$dir/munge/seed"
  host=$(hostname -s)
  # Ports of our own, so that a second cluster (another checkout's suite) does not collide.
  base=$((20000 + (RANDOM % 2000) * 2 + ($$ % 2) * 4000))
  cat > "$conf" <<CONF
ClusterName=graze-test
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$base
SlurmdPort=$((base + 1))
AuthType=auth/munge
AuthInfo=socket=$dir/munge/sock
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
ReturnToService=2
NodeName=$host CPUs=$(nproc) State=UNKNOWN
PartitionName=graze Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
  slurmctld -f "$conf"
  slurmd -f "$conf"
  for i in $(seq 120); do
    state=$(SLURM_CONF="$conf" sinfo -h -o %T 2>/dev/null || true)
    [ "$state" = idle ] && { echo "cluster.sh: node $host idle (ports $base, $((base + 1)))"; exit 0; }
    sleep 0.5
  done
  echo "cluster.sh: the node did not become idle in 60 s (state '$state')" >&2
  tail -n 20 "$dir"/log/*.log >&2 || true
  stop
  exit 1
  ;;
stop) stop ;;
*) echo "cluster.sh: start or stop, not '$cmd'" >&2; exit 2 ;;
esac
