#!/usr/bin/env bash
# Instruction counts (callgrind) of standard taps and discharges, for A/B decisions on a noisy
# machine.  Needs valgrind.
#   bash scripts/dev/count-instructions.sh SILO_BINARY [INPUTDIR]
# INPUTDIR holds warm{1.05,1.1,1.5,2.0}.csv (the reference deposit tapped 20 times at A); they are
# made there on the first call.
set -euo pipefail
silo=$(readlink -f "$1")
in=${2:-/tmp/silo-count-inputs}
mkdir -p "$in"
if [ ! -f "$in/warm2.0.csv" ]; then
  [ -f "$in/dep1.csv" ] || "$silo" deposit --n 1500 --width 24.78 --seed 1 --out "$in/dep1.csv" --quiet
  for A in 1.05 1.1 1.5 2.0; do
    "$silo" tap --in "$in/dep1.csv" --amplitude $A --taps 20 --seed 11 --out "$in/warm$A.csv" --quiet >/dev/null
  done
fi
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
count() {  # name, command...
  local name=$1; shift
  valgrind --tool=callgrind --callgrind-out-file="$tmp/cg" "$@" >/dev/null 2>"$tmp/log"
  local ir; ir=$(grep -E '^(summary|totals):' "$tmp/cg" | head -1 | awk '{print $2}')
  printf '%-14s %10.2f M\n' "$name" "$(echo "$ir / 1000000" | bc -l)"
}
for A in 1.05 1.1 1.5 2.0; do
  count "tap$A" "$silo" tap --in "$in/warm$A.csv" --amplitude $A --taps 3 --seed 5 --out "$tmp/t.csv" --quiet
done
count dis2.5_A1.5 "$silo" discharge --in "$in/warm1.5.csv" --aperture 2.5 --seed 3 --out "$tmp/d.csv" --quiet
count dis2.75_A2.0 "$silo" discharge --in "$in/warm2.0.csv" --aperture 2.75 --seed 3 --out "$tmp/d.csv" --quiet
count dis5_A1.1 "$silo" discharge --in "$in/warm1.1.csv" --aperture 5 --seed 3 --out "$tmp/d.csv" --quiet
