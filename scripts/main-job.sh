#!/usr/bin/env bash
# Installs what is missing, builds, and runs the main job on the quick default scene.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
out=${1:-out/quick}
mkdir -p "$out"
if build/bin/silo run --help >/dev/null 2>&1; then
  build/bin/silo run data/scenes/quick.toml --out "$out"
  echo "main job: results in $out (open $out/index.html)"
else
  build/bin/silo deposit --n 1500 --width 24.78 --delta 0.0062 --seed 1 --out "$out/deposit.csv"
  build/bin/silo check --in "$out/deposit.csv"
  echo "main job: reference deposit written to $out/deposit.csv"
fi
