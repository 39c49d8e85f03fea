#!/usr/bin/env bash
# Times one reference deposit (N = 1500, W = 24.78) with silo and with the DEM
# code LAMMPS (Debian package lammps, input bench/lammps/in.deposit2d)
# in the same run on the same machine, and prints the ratio.
# Usage: scripts/bench-vs-lammps.sh [LAMMPS_INPUT]
set -euo pipefail
cd "$(dirname "$0")/.."
input=${1:-bench/lammps/in.deposit2d}
[ -f "$input" ] || { echo "bench-vs-lammps: $input not found (give the LAMMPS input as the first argument)" >&2; exit 1; }
command -v lmp >/dev/null || { echo "bench-vs-lammps: lmp not found (apt-get install lammps)" >&2; exit 1; }
work=$(mktemp -d)
input=$(realpath "$input")
t0=$(date +%s.%N)
for seed in 1 2 3 4 5; do build/bin/silo deposit --n 1500 --width 24.78 --seed $seed --quiet --out "$work/silo_$seed.csv"; done
t1=$(date +%s.%N)
(cd "$work" && lmp -in "$input" -log log.deposit >/dev/null)
t2=$(date +%s.%N)
silo=$(echo "($t1 - $t0) / 5" | bc -l)
lammps=$(echo "$t2 - $t1" | bc -l)
grep SETTLED "$work/log.deposit" || true
printf 'silo deposit (mean of 5, wall incl. process start and file write): %.3f s\n' "$silo"
printf 'LAMMPS deposit and settle: %.1f s\n' "$lammps"
printf 'ratio LAMMPS / silo: %.0f\n' "$(echo "$lammps / $silo" | bc -l)"
rm -rf "$work"
