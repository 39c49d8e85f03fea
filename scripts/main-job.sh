#!/usr/bin/env bash
# Installs what is missing, builds the tool (only it: the tests build on the same configuration
# later, scripts/test.sh) and runs the main job on the quick default scene.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh silo
out=${1:-out/quick}
build/bin/silo run data/scenes/quick.toml --out "$out"
echo "main job: results in $out (open $out/index.html)"
