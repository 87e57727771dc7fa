#!/usr/bin/env bash
# Starts a single-node Slurm "cluster" on this machine (munge, slurmctld and slurmd on localhost),
# for the `slurm` test and for trying the sweep scripts. Needs root and Debian's slurm-wlm and
# munge. Idempotent: leaves running daemons alone. No cgroups (proctrack/linuxproc, task/none).
#   tools/slurm/local_cluster.sh start [--force] | stop
# It writes slurm.conf (VTRB_SLURM_CONF, default /etc/slurm/slurm.conf; another path is passed to
# the daemons and the Slurm commands as SLURM_CONF) with a first line that marks it as its own. A
# slurm.conf that it did not write (this machine's own Slurm set-up) is left alone: the script
# stops with exit code 3, unless asked to replace it with `start --force` or
# VTRB_SLURM_FORCE=1. Its own file (or one from an earlier version of it, which began with
# "ClusterName=vtrbench") it rewrites without asking.
set -euo pipefail
[ "$(id -u)" -eq 0 ] || { echo "local_cluster.sh: needs root" >&2; exit 2; }
action=${1:-start}
force=${VTRB_SLURM_FORCE:-0}
case "${2:-}" in
  "") ;;
  --force) force=1 ;;
  *) echo "usage: local_cluster.sh start [--force] | stop" >&2; exit 2 ;;
esac
conf=${VTRB_SLURM_CONF:-/etc/slurm/slurm.conf}
[ "$conf" = /etc/slurm/slurm.conf ] || export SLURM_CONF=$conf
marker="# Written by vtrbench tools/slurm/local_cluster.sh (a single-node cluster on localhost)."

if [ "$action" = stop ]; then
  for pid_file in /run/slurmd.pid /run/slurmctld.pid /run/munge/munged.pid; do
    [ -f "$pid_file" ] && kill "$(cat "$pid_file")" 2>/dev/null || true
  done
  exit 0
fi
[ "$action" = start ] || { echo "usage: local_cluster.sh start [--force] | stop" >&2; exit 2; }

# Someone else's slurm.conf: stop before anything is changed.
if [ -e "$conf" ] && [ "$force" != 1 ]; then
  first=$(head -n 1 "$conf" 2>/dev/null || true)
  if [ "$first" != "$marker" ] && [ "$first" != "ClusterName=vtrbench" ]; then
    {
      echo "local_cluster.sh: $conf exists and was not written by this script; leaving it alone."
      echo "local_cluster.sh: to replace it with a single-node configuration (its daemons then"
      echo "local_cluster.sh: run this machine's Slurm), run: $0 start --force  (or VTRB_SLURM_FORCE=1)"
    } >&2
    exit 3
  fi
fi
host=$(hostname -s)
cpus=$(nproc)

# Munge: a key, then the daemon.
if [ ! -s /etc/munge/munge.key ]; then
  mkdir -p /etc/munge
  dd if=/dev/urandom of=/etc/munge/munge.key bs=1 count=1024 status=none
fi
chown munge:munge /etc/munge/munge.key 2>/dev/null || true
chmod 400 /etc/munge/munge.key
mkdir -p /run/munge /var/log/munge /var/lib/munge
chown munge:munge /run/munge /var/log/munge /var/lib/munge 2>/dev/null || true
if ! munge -n </dev/null >/dev/null 2>&1; then
  runuser -u munge -- /usr/sbin/munged
  sleep 1
fi

# slurm.conf for this host only.
mkdir -p "$(dirname "$conf")" /var/spool/slurmctld /var/spool/slurmd /var/log/slurm
cat >"$conf.tmp.$$" <<CONF
$marker
ClusterName=vtrbench
SlurmctldHost=$host(127.0.0.1)
AuthType=auth/munge
SlurmUser=root
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SlurmctldPidFile=/run/slurmctld.pid
SlurmdPidFile=/run/slurmd.pid
StateSaveLocation=/var/spool/slurmctld
SlurmdSpoolDir=/var/spool/slurmd
SlurmctldLogFile=/var/log/slurm/slurmctld.log
SlurmdLogFile=/var/log/slurm/slurmd.log
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP OverSubscribe=NO
CONF
mv -f "$conf.tmp.$$" "$conf"

# The daemons (children inherit this shell's niceness).
pgrep -x slurmctld >/dev/null || slurmctld
pgrep -x slurmd >/dev/null || slurmd
for _ in $(seq 60); do
  state=$(sinfo -h -n "$host" -o %t 2>/dev/null || true)
  case "$state" in
    idle*|mix*|alloc*) echo "local_cluster: $host $state"; exit 0 ;;
    down*|drain*) scontrol update nodename="$host" state=resume 2>/dev/null || true ;;
  esac
  sleep 1
done
echo "local_cluster: the node did not come up (see /var/log/slurm/)" >&2
exit 1
