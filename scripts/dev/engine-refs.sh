#!/usr/bin/env bash
# Engine outputs for byte-identity checks of performance work.
#   bash scripts/dev/engine-refs.sh SILO_BINARY OUTDIR
# writes deposits, taps (lock-step and --eager), and discharges of several containers and size
# distributions into OUTDIR; compare two such folders with engine-cmp.sh.  Timing fields
# ("seconds") are removed from the JSON summaries so that only results are compared.
set -euo pipefail
silo=$(readlink -f "$1")
out=$2
mkdir -p "$out"
cd "$out"
strip() { sed -E 's/"seconds": *[0-9.eE+-]+,?//g'; }
q=--quiet
# deposits: reference size (two seeds), bidisperse, periodic, uniform sizes
"$silo" deposit --n 1500 --width 24.78 --seed 1 --out dep1.csv $q
"$silo" deposit --n 1500 --width 24.78 --seed 2 --out dep2.csv $q
"$silo" deposit --n 1500 --width 24.78 --seed 1 --out dep1e.csv --eager $q
"$silo" deposit --n 400 --width 12 --seed 3 --fraction2 0.5 --radius2 0.7 --out depbi.csv $q
"$silo" deposit --n 600 --width 15 --seed 4 --periodic --out depper.csv $q
"$silo" deposit --n 500 --width 14 --seed 5 --distribution uniform --radius-min 0.4 --radius-max 0.6 \
  --out depuni.csv $q
for A in 1.05 1.1 1.5 2.0; do
  "$silo" tap --in dep1.csv --amplitude $A --taps 6 --seed 7 --out tap$A.csv $q | strip > tap$A.json
  "$silo" tap --in dep1.csv --amplitude $A --taps 6 --seed 7 --out tap${A}e.csv --eager $q | strip > tap${A}e.json
  "$silo" discharge --in tap$A.csv --aperture 2.5 --seed 3 --out dis_tap$A.csv $q | strip > dis_tap$A.json
  "$silo" discharge --in tap$A.csv --aperture 2.5 --seed 3 --out dis_tap${A}e.csv --eager $q | strip > dis_tap${A}e.json
done
"$silo" tap --in dep1.csv --amplitude 1.5 --taps 6 --seed 7 --index delaunay --out tapdel.csv $q | strip > tapdel.json
for k in bi per uni; do
  "$silo" tap --in dep$k.csv --amplitude 1.5 --taps 6 --seed 7 --out tap$k.csv $q | strip > tap$k.json
  "$silo" discharge --in dep$k.csv --aperture 2.5 --seed 3 --out dis$k.csv $q | strip > dis$k.json
done
for d in 1 2; do
  for D in 2.5 3.5 5.0; do
    "$silo" discharge --in dep$d.csv --aperture $D --seed 3 --out dis${d}_$D.csv $q | strip > dis${d}_$D.json
  done
done
"$silo" discharge --in dep1.csv --aperture 3.5 --seed 3 --out dis1_3.5e.csv --eager $q | strip > dis1_3.5e.json
echo "$(ls | wc -l) files in $out"
