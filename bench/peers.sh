#!/usr/bin/env bash
# Side-by-side step cost against LAMMPS on the peers' 7,000-disc packing (../shared/peers/):
# same stiffness, friction, dt and step count, measured in this one run. Not part of CI.
#   bash bench/peers.sh [STEPS]      (default 20000)
set -euo pipefail
cd "$(dirname "$0")/.."
steps=${1:-20000}
peers=$(cd ../shared/peers && pwd)
command -v lmp >/dev/null || { apt-get update -qq && apt-get install -y -qq lammps >/dev/null; }
cargo build --release --example step_cost -q

# LAMMPS: "Loop time of T on N procs for S steps"; contacts printed by the deck.
lammps() { # ranks
    local log; log=$(mktemp)
    (cd "$peers" && if [ "$1" = 1 ]; then lmp -var PAIR hh -var NSTEPS "$steps" -in in.bench -log none;
     else mpirun.openmpi --allow-run-as-root -np "$1" lmp -var PAIR hh -var NSTEPS "$steps" -in in.bench -log none; fi) > "$log" 2>&1
    local t nc
    t=$(awk '/^Loop time of/ {v=$4} END {print v}' "$log")
    nc=$(awk '/CONTACTS_START/ {print $2}' "$log")
    awk -v t="$t" -v nc="$nc" -v s="$steps" 'BEGIN {printf "%.1f %d %.2f\n", t*1e9/s/nc, nc, t}'
}
ours() { # scene -> ns per contact-step (the 7th column of step_cost's table row)
    ./target/release/examples/step_cost "$1" --steps "$steps" --static | awk -F'|' 'END {gsub(/ /, "", $8); print $8}'
}

bonded=$(mktemp --suffix .ron -p bench)
trap 'rm -f "$bonded"' EXIT
sed 's/bond_rate: 0.0/bond_rate: 1.0/' bench/peers_7000.ron > "$bonded"

read -r l1 nc t1 <<<"$(lammps 1)"
read -r l2 _ t2 <<<"$(lammps 2)"
o1=$(ours bench/peers_7000.ron)
ob=$(ours "$bonded")
echo "peer case: 7000 discs, $nc contacts (LAMMPS count), $steps steps, dt 1e-6 s"
printf "%-40s %10s %8s\n" "run" "ns/c-step" "ratio"
printf "%-40s %10.1f %8s\n" "LAMMPS gran/hooke/history, 1 rank" "$l1" "1.00"
printf "%-40s %10.1f %8s\n" "LAMMPS gran/hooke/history, 2 ranks" "$l2" "$(awk -v a="$l2" -v b="$l1" 'BEGIN{printf "%.2f", a/b}')"
printf "%-40s %10.1f %8s\n" "loess-dem unbonded, 1 thread" "$o1" "$(awk -v a="$o1" -v b="$l1" 'BEGIN{printf "%.2f", a/b}')"
printf "%-40s %10.1f %8s\n" "loess-dem bonded (all contacts), 1 thread" "$ob" "$(awk -v a="$ob" -v b="$l1" 'BEGIN{printf "%.2f", a/b}')"
echo "(one test runs on one thread; the 2-thread figure of loess-dem is the same until the force pass is parallel)"
