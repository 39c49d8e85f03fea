#!/usr/bin/env bash
# Installs what is missing, builds, and runs the whole test suite (ctest), then
# the same suite built with AddressSanitizer and UndefinedBehaviorSanitizer.
# SILO_SKIP_SANITIZE=1 skips the sanitizer pass (quicker local runs). The release build is the
# main job's (scripts/build.sh: warnings as errors, so CI (.ci/run) fails on a warning): after
# the main job only the tests and benchmarks are left to build.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
ctest --test-dir build --output-on-failure -j"$(nproc)" --timeout 600
if [ "${SILO_SKIP_SANITIZE:-0}" != 1 ]; then
  bash scripts/test-sanitize.sh
fi
