#!/usr/bin/env bash
# Installs what is missing, configures build/ and builds the targets given (everything without
# arguments: `bash scripts/build.sh silo` builds the tool alone). The main job and the tests share
# this one configuration (Release, warnings as errors as in CI, ccache when installed), so the
# tests build on what the main job built instead of starting over.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
source scripts/compiler-launcher.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DSILO_WERROR=ON "${silo_launcher[@]}" >/dev/null
targets=()
for t in "$@"; do targets+=(--target "$t"); done
cmake --build build -j"$(nproc)" "${targets[@]}"
