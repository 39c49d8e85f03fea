#!/usr/bin/env bash
# Builds the whole test suite with AddressSanitizer and UndefinedBehaviorSanitizer
# into build-sanitize/ and runs it. Any sanitizer report fails the run.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
# -O1 with line tables: fast enough to run the whole suite, cheap to compile,
# and sanitizer reports still name file and line.
source scripts/compiler-launcher.sh
cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=None "${silo_launcher[@]}" -DCMAKE_CXX_FLAGS="-O1 -g1" -DSILO_SANITIZE=ON \
  -DSILO_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build-sanitize -j"$(nproc)"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1
export LSAN_OPTIONS=suppressions=$PWD/tests/sanitizer/lsan.supp
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# The Python module is not built here (SILO_BUILD_PYTHON is off under SILO_SANITIZE: an
# instrumented extension would need the sanitizer runtime preloaded into /usr/bin/python3), so
# the `python` tests exist only in, and run in, the release pass.
# The install test only repackages the libraries already tested here, and the browser tests
# exercise JavaScript in Chromium, not sanitized code: both run in the release pass. The `mpi`
# tests run in the release pass too: OpenMPI's own start-up allocations, never freed, would be
# reported by LeakSanitizer; the scheduler and the work jobs they drive are unit-tested here.
ctest --test-dir build-sanitize --output-on-failure -j"$(nproc)" --timeout 900 -LE "install|browser|mpi"
