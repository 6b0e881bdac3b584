#!/bin/bash
# A single-node Slurm cluster on this machine, for trying the campaign scripts and for the test
# (tests/cluster): Debian's slurm-wlm and munge, run as root without systemd, everything (key,
# configuration, state, logs, pid files) inside DIR, on free private ports, bound to 127.0.0.1.
#   docker/slurm/local-cluster.sh start DIR   writes DIR/slurm.conf, starts munged, slurmctld, slurmd,
#                                             waits until the node takes jobs; exit 3 when
#                                             slurmd cannot run here (no cgroup file system)
#   docker/slurm/local-cluster.sh stop DIR    stops the three daemons by the pids in their pid files
# Clients then need SLURM_CONF=DIR/slurm.conf. See docker/slurm/README.md for why each setting.
set -euo pipefail
verb=${1:-}
d=${2:-}
[ -n "$verb" ] && [ -n "$d" ] || { sed -n '2,8p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }

free_port() {
  /usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}

stop() {
  local f pid
  for f in "$d/run/slurmd.pid" "$d/run/slurmctld.pid" "$d/munge/munged.pid"; do
    [ -f "$f" ] || continue
    pid=$(cat "$f")
    kill "$pid" 2>/dev/null || true
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
    rm -f "$f"
  done
}

case "$verb" in
  stop) stop; exit 0 ;;
  start) ;;
  *) echo "local-cluster.sh: unknown verb $verb (start, stop)" >&2; exit 2 ;;
esac

for p in munged mungekey slurmctld slurmd; do
  command -v "$p" >/dev/null || { echo "local-cluster.sh: $p is missing (Debian packages slurm-wlm and munge)" >&2; exit 2; }
done
d=$(realpath -m "$d")
mkdir -p "$d/munge" "$d/spool/ctld" "$d/spool/d" "$d/log" "$d/run"
chmod 700 "$d/munge"
mungekey --create --keyfile="$d/munge/munge.key" --force
chmod 600 "$d/munge/munge.key"
# --force: munged otherwise refuses a key and socket outside its packaged, root-owned directories.
munged --key-file="$d/munge/munge.key" --socket="$d/munge/munge.socket" --pid-file="$d/munge/munged.pid" \
       --log-file="$d/munge/munged.log" --seed-file="$d/munge/munged.seed" --force

host=$(hostname -s)
node=$(slurmd -C | head -1)
cpus=$(sed -n 's/.* CPUs=\([0-9]*\).*/\1/p' <<<"$node")
mem=$(sed -n 's/.* RealMemory=\([0-9]*\).*/\1/p' <<<"$node")
ctld_port=$(free_port)
d_port=$(free_port)
while [ "$d_port" = "$ctld_port" ]; do d_port=$(free_port); done
cat > "$d/slurm.conf" <<CONF
# Written by docker/slurm/local-cluster.sh; see docker/slurm/README.md.
ClusterName=hstsim-local
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$d_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$d/munge/munge.socket
# No cgroup plugin: process tracking by /proc, no task containment, no accounting.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
SchedulerParameters=bf_interval=1
MpiDefault=none
MailProg=/bin/true
ReturnToService=2
StateSaveLocation=$d/spool/ctld
SlurmdSpoolDir=$d/spool/d
SlurmctldPidFile=$d/run/slurmctld.pid
SlurmdPidFile=$d/run/slurmd.pid
SlurmctldLogFile=$d/log/slurmctld.log
SlurmdLogFile=$d/log/slurmd.log
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$d/slurm.conf
# -i: ignore state from an earlier start (there is none: a fresh StateSaveLocation).
slurmctld -i -f "$d/slurm.conf"
if ! slurmd -f "$d/slurm.conf"; then
  # Slurm 22.05's slurmd initialises its cgroup plugin even with proctrack/linuxproc and task/none
  # (cgroup.conf cannot disable it before 23.02): without a cgroup file system it cannot start.
  if grep -q "Unable to initialize cgroup plugin" "$d/log/slurmd.log" 2>/dev/null; then
    echo "local-cluster.sh: slurmd cannot start: Slurm 22.05 needs a cgroup file system at /sys/fs/cgroup" \
         "and this machine has none mounted (a chroot or a container without it?)" >&2
    tail -n 3 "$d/log/slurmd.log" >&2
    stop
    exit 3
  fi
  echo "local-cluster.sh: slurmd did not start; logs in $d/log" >&2
  tail -n 20 "$d/log/slurmd.log" >&2 || true
  stop
  exit 1
fi
for _ in $(seq 300); do
  if sinfo -h -o '%t' 2>/dev/null | grep -qx 'idle'; then
    echo "local-cluster.sh: node $host idle; SLURM_CONF=$d/slurm.conf"
    exit 0
  fi
  sleep 0.1
done
echo "local-cluster.sh: the node did not come up; logs in $d/log" >&2
tail -n 20 "$d/log/slurmctld.log" "$d/log/slurmd.log" >&2 || true
stop
exit 1
