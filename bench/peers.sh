#!/usr/bin/env bash
# Side-by-side step cost against LAMMPS on the peers' 7,000-disc packing (../shared/peers/):
# same stiffness, friction, dt and step count, measured in this one run. Not part of CI.
#   bash bench/peers.sh [STEPS] [REPEATS]      (defaults 20000 and 3)
# Every configuration runs REPEATS times, the configurations taking turns, and the fastest run
# of each is reported, with the spread of its runs: on a shared machine the fastest run is the
# one the other tenants disturbed least, and taking turns exposes every configuration to the
# same spells of noise.
set -euo pipefail
cd "$(dirname "$0")/.."
steps=${1:-20000}
repeats=${2:-3}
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

configs=(l1 l2 u1 u2 b1 b2)
declare -A runs
for ((r = 0; r < repeats; r++)); do
    for c in "${configs[@]}"; do
        case $c in
        l1) read -r v nc _ <<<"$(lammps 1)" ;;
        l2) read -r v _ _ <<<"$(lammps 2)" ;;
        u1) v=$(ours bench/peers_7000.ron 1) ;;
        u2) v=$(ours bench/peers_7000.ron 2) ;;
        b1) v=$(ours "$bonded" 1) ;;
        b2) v=$(ours "$bonded" 2) ;;
        esac
        runs[$c]="${runs[$c]:-} $v"
    done
done
fastest() { tr ' ' '\n' <<<"${runs[$1]}" | awk 'NF {if (m == "" || $1 < m) m = $1} END {print m}'; }
spread() { tr ' ' '\n' <<<"${runs[$1]}" | awk 'NF {if (lo == "" || $1 < lo) lo = $1; if ($1 > hi) hi = $1} END {printf "%.1f-%.1f", lo, hi}'; }
for c in "${configs[@]}"; do declare "$c=$(fastest "$c")"; done
ratio() { awk -v a="$1" -v b="$2" 'BEGIN{printf "%.2f", a/b}'; }
echo "peer case: 7000 discs, $nc contacts (LAMMPS count), $steps steps, dt 1e-6 s, fastest of $repeats runs each"
printf "%-44s %10s %14s %14s %14s\n" "run" "ns/c-step" "/ LAMMPS 1 rank" "/ LAMMPS same count" "runs' spread"
row() { printf "%-44s %10.1f %14s %14s %14s\n" "$1" "${!2}" "$(ratio "${!2}" "$l1")" "$(ratio "${!2}" "${!3}")" "$(spread "$2")"; }
row "LAMMPS gran/hooke/history, 1 rank" l1 l1
row "LAMMPS gran/hooke/history, 2 ranks" l2 l2
row "loess-dem unbonded, 1 thread" u1 l1
row "loess-dem unbonded, 2 threads" u2 l2
row "loess-dem bonded (all contacts), 1 thread" b1 l1
row "loess-dem bonded (all contacts), 2 threads" b2 l2
echo "2 threads against 1: LAMMPS $(ratio "$l1" "$l2")x, loess-dem unbonded $(ratio "$u1" "$u2")x, bonded $(ratio "$b1" "$b2")x"
echo "(ns per contact-step of wall time: the same work shared by more threads counts less time)"
