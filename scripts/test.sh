#!/usr/bin/env bash
# Installs what is missing, builds, and runs the whole test suite (ctest), then
# the same suite built with AddressSanitizer and UndefinedBehaviorSanitizer.
# SILO_SKIP_SANITIZE=1 skips the sanitizer pass (quicker local runs). The release
# build treats warnings as errors (SILO_WERROR), so CI (.ci/run) fails on a warning.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh -DSILO_WERROR=ON
ctest --test-dir build --output-on-failure -j"$(nproc)" --timeout 600
if [ "${SILO_SKIP_SANITIZE:-0}" != 1 ]; then
  bash scripts/test-sanitize.sh
fi
