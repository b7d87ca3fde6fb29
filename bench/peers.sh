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
ours() { # scene threads -> ns per contact-step (the ns/contact-step column of step_cost's row)
    ./target/release/examples/step_cost "$1" --steps "$steps" --static --threads "$2" | awk -F'|' 'END {gsub(/ /, "", $9); print $9}'
}

bonded=$(mktemp --suffix .ron -p bench)
trap 'rm -f "$bonded"' EXIT
sed 's/bond_rate: 0.0/bond_rate: 1.0/' bench/peers_7000.ron > "$bonded"

read -r l1 nc t1 <<<"$(lammps 1)"
read -r l2 _ t2 <<<"$(lammps 2)"
u1=$(ours bench/peers_7000.ron 1)
u2=$(ours bench/peers_7000.ron 2)
b1=$(ours "$bonded" 1)
b2=$(ours "$bonded" 2)
ratio() { awk -v a="$1" -v b="$2" 'BEGIN{printf "%.2f", a/b}'; }
echo "peer case: 7000 discs, $nc contacts (LAMMPS count), $steps steps, dt 1e-6 s"
printf "%-44s %10s %14s %14s\n" "run" "ns/c-step" "/ LAMMPS 1 rank" "/ LAMMPS same count"
printf "%-44s %10.1f %14s %14s\n" "LAMMPS gran/hooke/history, 1 rank" "$l1" "1.00" "1.00"
printf "%-44s %10.1f %14s %14s\n" "LAMMPS gran/hooke/history, 2 ranks" "$l2" "$(ratio "$l2" "$l1")" "1.00"
printf "%-44s %10.1f %14s %14s\n" "loess-dem unbonded, 1 thread" "$u1" "$(ratio "$u1" "$l1")" "$(ratio "$u1" "$l1")"
printf "%-44s %10.1f %14s %14s\n" "loess-dem unbonded, 2 threads" "$u2" "$(ratio "$u2" "$l1")" "$(ratio "$u2" "$l2")"
printf "%-44s %10.1f %14s %14s\n" "loess-dem bonded (all contacts), 1 thread" "$b1" "$(ratio "$b1" "$l1")" "$(ratio "$b1" "$l1")"
printf "%-44s %10.1f %14s %14s\n" "loess-dem bonded (all contacts), 2 threads" "$b2" "$(ratio "$b2" "$l1")" "$(ratio "$b2" "$l2")"
echo "(ns per contact-step of wall time: the same work shared by more threads counts less time)"
