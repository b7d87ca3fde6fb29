#!/usr/bin/env bash
# A real one-node Slurm for the cluster tests: installs Debian's slurm-wlm and munge if they
# are missing (as root), writes a slurm.conf for this host (its CPUs, one partition `debug`),
# starts munged, slurmctld and slurmd, and waits until sinfo shows the node idle.
# `tests/slurm/start.sh stop` stops the daemons again. Everything lives in $SLURM_HOME
# (default /tmp/loess-dem-slurm), so that nothing of the host's own Slurm is touched.
set -euo pipefail

home=${SLURM_HOME:-/tmp/loess-dem-slurm}
conf="$home/slurm.conf"

# Stops the daemons and waits (up to 10 s each) until they have exited.
stop() {
    for pidfile in "$home"/slurmd.pid "$home"/slurmctld.pid "$home"/munged.pid; do
        if [ -f "$pidfile" ]; then
            pid=$(cat "$pidfile")
            kill "$pid" 2>/dev/null || true
            for _ in $(seq 1 100); do
                kill -0 "$pid" 2>/dev/null || break
                sleep 0.1
            done
            rm -f "$pidfile"
        fi
    done
}

if [ "${1:-}" = stop ]; then
    stop
    echo "slurm stopped"
    exit 0
fi

if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
    if [ "$(id -u)" -ne 0 ]; then
        echo "slurm-wlm and munge are missing, and installing them needs root" >&2
        exit 1
    fi
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    apt-get install -y -qq --no-install-recommends slurm-wlm munge >/dev/null
fi

stop
mkdir -p "$home"/{spool/ctld,spool/d,log,munge}
chmod 700 "$home/munge"
host=$(hostname -s)
cpus=$(nproc)
# slurmd reports the memory it sees; ask for a little less so that the node is not drained.
memory=$(( $(awk '/MemTotal/ {print int($2 / 1024)}' /proc/meminfo) * 9 / 10 ))
user=$(id -un)

# Munge: a key of our own and a socket in $home.
key="$home/munge/munge.key"
[ -f "$key" ] || { dd if=/dev/urandom of="$key" bs=1024 count=1 status=none; chmod 400 "$key"; }
socket="$home/munge/munge.socket"
munged --key-file="$key" --socket="$socket" --pid-file="$home/munged.pid" \
    --log-file="$home/log/munged.log" --seed-file="$home/munge/munged.seed" --force

cat >"$conf" <<EOF
ClusterName=loessdem
SlurmctldHost=$host
SlurmUser=$user
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$socket
CredType=cred/munge
StateSaveLocation=$home/spool/ctld
SlurmdSpoolDir=$home/spool/d
SlurmctldPidFile=$home/slurmctld.pid
SlurmdPidFile=$home/slurmd.pid
SlurmctldLogFile=$home/log/slurmctld.log
SlurmdLogFile=$home/log/slurmd.log
SlurmctldPort=16817
SlurmdPort=16818
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MaxArraySize=10001
NodeName=$host CPUs=$cpus RealMemory=$memory State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF

export SLURM_CONF="$conf"
slurmctld -f "$conf"
slurmd -f "$conf"

for _ in $(seq 1 60); do
    if sinfo -h -o '%t' 2>/dev/null | grep -qx idle; then
        echo "slurm up: node $host, $cpus CPUs, partition debug; export SLURM_CONF=$conf"
        exit 0
    fi
    sleep 1
done
echo "slurm did not come up; its logs:" >&2
tail -n 20 "$home"/log/*.log >&2 || true
stop
exit 1
