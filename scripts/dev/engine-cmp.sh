#!/usr/bin/env bash
# Compares two folders written by engine-refs.sh, file by file.
#   bash scripts/dev/engine-cmp.sh REFDIR OUTDIR
set -uo pipefail
ref=$1; out=$2; bad=0; n=0
for f in "$ref"/*; do
  b=$(basename "$f"); n=$((n + 1))
  if ! cmp -s "$f" "$out/$b"; then echo "DIFFERS: $b"; bad=$((bad + 1)); fi
done
[ "$(ls "$out" | wc -l)" = "$n" ] || { echo "file counts differ: $n against $(ls "$out" | wc -l)"; bad=$((bad + 1)); }
if [ $bad = 0 ]; then echo "all $n files identical"; else echo "$bad of $n differ"; exit 1; fi
