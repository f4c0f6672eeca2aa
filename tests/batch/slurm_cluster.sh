#!/usr/bin/env bash
# A single-node Slurm cluster on localhost for the batch test (tests/batch/slurm_batch_test.cc), in a
# scratch folder: its own munge key and socket, its own ports, state and spool folders, as root.
#   slurm_cluster.sh start DIR PORT   writes DIR/slurm.conf, starts munged, slurmctld, slurmd; waits (at most
#                                     30 s) until the node is idle. Exit 0 = ready; SLURM_CONF=DIR/slurm.conf.
#   slurm_cluster.sh stop DIR         cancels jobs, stops the daemons (by their pid files), waits for them.
set -u
cmd=$1
dir=$2

stop_pid() {  # the daemon whose pid file is $1, by its pid only
  [ -f "$1" ] || return 0
  local pid
  pid=$(cat "$1")
  kill "$pid" 2>/dev/null || return 0
  for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || return 0; sleep 0.1; done
  kill -9 "$pid" 2>/dev/null
}

if [ "$cmd" = stop ]; then
  export SLURM_CONF=$dir/slurm.conf
  if [ -f "$dir/slurmctld.pid" ] && kill -0 "$(cat "$dir/slurmctld.pid")" 2>/dev/null; then
    timeout 10 scancel --full --quiet --user=root 2>/dev/null
  fi
  stop_pid "$dir/slurmd.pid"
  stop_pid "$dir/slurmctld.pid"
  stop_pid "$dir/munged.pid"
  exit 0
fi

port=$3
host=$(hostname -s)
if [ ${#dir} -gt 80 ]; then echo "slurm_cluster.sh: $dir is too long for munged's socket path" >&2; exit 1; fi
mkdir -p "$dir/state" "$dir/spool"
chmod 700 "$dir"
mungekey --create --keyfile="$dir/munge.key" >/dev/null 2>&1 || exit 1
chmod 600 "$dir/munge.key"
munged --force --socket="$dir/munge.sock" --key-file="$dir/munge.key" --log-file="$dir/munged.log" \
  --pid-file="$dir/munged.pid" --seed-file="$dir/munged.seed" || exit 1
cat >"$dir/slurm.conf" <<CONF
ClusterName=pgfftest
SlurmctldHost=$host
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
AuthInfo=socket=$dir/munge.sock
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
SchedulerType=sched/builtin
SchedulerParameters=sched_interval=1
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
NodeName=$host CPUs=2 State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$dir/slurm.conf
slurmctld -f "$SLURM_CONF" || exit 1
slurmd -f "$SLURM_CONF" || exit 1
for _ in $(seq 60); do
  [ "$(sinfo --noheader --format=%t 2>/dev/null)" = idle ] && exit 0
  sleep 0.5
done
echo "slurm_cluster.sh: the node did not become idle within 30 s" >&2
exit 1
