#!/usr/bin/env bash
# A one-node SLURM cluster on this machine, for the SLURM test of sharded
# sweeps (coordinator/tests/it/slurm.rs) and for trying the job-array
# script by hand:
#
#   tests/slurm/cluster.sh start DIR   # munged, slurmctld, slurmd; waits for the node
#   export SLURM_CONF=DIR/slurm.conf   # then sbatch, squeue, sinfo as usual
#   tests/slurm/cluster.sh stop DIR    # stops the three daemons
#
# Everything lives in DIR (which must be absolute): a munge key and socket
# of its own, slurm.conf, state, spool, logs and pid files, on ports found
# free, so it touches no system-wide SLURM or munge and two clusters may
# run side by side. The node is this machine (`hostname -s`), its CPUs from
# `nproc`, its memory from `slurmd -C`; no cgroups (process tracking by
# /proc, no task binding), no accounting database: finished jobs are
# recorded by jobcomp/filetxt in DIR/jobcomp.log.
#
# Needs Debian's slurm-wlm and munge (.ci/run installs them) and root: the
# daemons start jobs as the submitting user. `start` exits 3 with the
# reason on stderr when the cluster cannot be had here (missing programs,
# not root), 1 when it was tried and failed (the logs' tails printed), 0
# when `sinfo` shows the node idle. `stop` is safe to repeat.
set -euo pipefail

usage() { echo "usage: $0 start|stop DIR (an absolute path)" >&2; exit 2; }
[ $# -eq 2 ] || usage
cmd=$1
dir=$2
case "$dir" in /*) ;; *) usage ;; esac

# Waits (bounded) for a pid file to name a live process.
wait_pid() {
    local file=$1 what=$2
    for _ in $(seq 1 100); do
        if [ -s "$file" ] && kill -0 "$(cat "$file")" 2>/dev/null; then return 0; fi
        sleep 0.1
    done
    echo "$what did not start" >&2
    return 1
}

# Stops the process of a pid file: TERM, then KILL after 10 s.
stop_pid() {
    local file=$1
    [ -s "$file" ] || return 0
    local pid
    pid=$(cat "$file")
    if kill -0 "$pid" 2>/dev/null; then
        kill -TERM "$pid" 2>/dev/null || true
        for _ in $(seq 1 100); do
            kill -0 "$pid" 2>/dev/null || break
            sleep 0.1
        done
        kill -0 "$pid" 2>/dev/null && kill -KILL "$pid" 2>/dev/null || true
    fi
    rm -f "$file"
}

# A TCP port nobody listens on, from a start that differs between folders.
free_port() {
    local p=$1
    while ss -Hltn "sport = :$p" | grep -q .; do p=$((p + 1)); done
    echo "$p"
}

failed() {
    echo "$1; the logs end with:" >&2
    for log in "$dir"/log/*.log; do
        [ -f "$log" ] && { echo "== $log" >&2; tail -n 15 "$log" >&2; }
    done
    "$0" stop "$dir" || true
    exit 1
}

case "$cmd" in
start)
    for p in munged slurmctld slurmd sinfo sbatch; do
        command -v "$p" >/dev/null 2>&1 || { echo "no $p (Debian: apt-get install slurm-wlm munge)" >&2; exit 3; }
    done
    [ "$(id -u)" = 0 ] || { echo "not root: slurmd must start jobs as their user" >&2; exit 3; }
    mkdir -p "$dir"/{munge,state,spool,log,run}
    chmod 700 "$dir/munge"
    if [ ! -s "$dir/munge/munge.key" ]; then
        (umask 077 && dd if=/dev/urandom of="$dir/munge/munge.key" bs=1 count=1024 status=none)
    fi
    munged --key-file="$dir/munge/munge.key" --socket="$dir/munge/munge.socket" \
        --pid-file="$dir/run/munged.pid" --log-file="$dir/log/munged.log" \
        --seed-file="$dir/munge/munged.seed" --force \
        || failed "munged did not start"
    wait_pid "$dir/run/munged.pid" munged || failed "munged did not start"

    node=$(hostname -s)
    cpus=$(nproc)
    memory=$(slurmd -C | sed -n 's/.*RealMemory=\([0-9]*\).*/\1/p')
    # A start that differs between folders, so two clusters seldom probe
    # the same ports.
    base=$((20000 + $(printf '%s' "$dir" | cksum | cut -d' ' -f1) % 20000))
    ctld_port=$(free_port "$base")
    slurmd_port=$(free_port $((ctld_port + 1)))
    cluster="c$(printf '%s' "$dir" | cksum | cut -d' ' -f1)"
    cat >"$dir/slurm.conf" <<EOF
# Written by tests/slurm/cluster.sh: one node, this machine.
ClusterName=$cluster
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge/munge.socket
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool/slurmd-%n
SlurmctldPidFile=$dir/run/slurmctld.pid
SlurmdPidFile=$dir/run/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/filetxt
JobCompLoc=$dir/jobcomp.log
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MpiDefault=none
SwitchType=switch/none
MaxArraySize=10001
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
MinJobAge=300
KillWait=5
Waittime=0
NodeName=$node NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$memory State=UNKNOWN
PartitionName=debug Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
    export SLURM_CONF="$dir/slurm.conf"
    slurmctld -f "$SLURM_CONF" -i || failed "slurmctld did not start"
    wait_pid "$dir/run/slurmctld.pid" slurmctld || failed "slurmctld did not start"
    slurmd -f "$SLURM_CONF" || failed "slurmd did not start"
    wait_pid "$dir/run/slurmd.pid" slurmd || failed "slurmd did not start"
    # The node registers within a few seconds; 60 s is the bound.
    for _ in $(seq 1 120); do
        state=$(sinfo -h -n "$node" -o %t 2>/dev/null || true)
        if [ "$state" = idle ]; then
            echo "SLURM_CONF=$SLURM_CONF"
            exit 0
        fi
        sleep 0.5
    done
    failed "node $node not idle within 60 s (sinfo says: ${state:-nothing})"
    ;;
stop)
    stop_pid "$dir/run/slurmd.pid"
    stop_pid "$dir/run/slurmctld.pid"
    stop_pid "$dir/run/munged.pid"
    ;;
*) usage ;;
esac
