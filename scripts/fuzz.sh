#!/usr/bin/env bash
# Builds the libFuzzer targets in fuzz/ with AddressSanitizer and UBSan (clang++,
# plain command lines into build-fuzz/) and runs each for SECONDS (default 60).
# The committed seeds in fuzz/corpus/<target>/ are read, never written; new
# inputs go to build-fuzz/corpus/<target>/, crashes to build-fuzz/artifacts/<target>/.
#   scripts/fuzz.sh [SECONDS]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
out=build-fuzz
mkdir -p "$out"
cxx=${CXX_FUZZ:-clang++}
# toml++ is linked from Debian's compiled library, exactly as the silo binary uses it
# (TOML_HEADER_ONLY=0); its header-only form compiled by clang trips an internal
# assertion of toml++ 3.3 (upstream PR #301) that the shipped library does not have.
flags=(-std=c++20 -O1 -g -fno-omit-frame-pointer -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
  -I. -DTOML_HEADER_ONLY=0)
# Sources of the readers under test (toml++ is compiled header-only, so it is instrumented too).
common=(core/io/packing_io.cpp core/io/atomic_file.cpp core/io/packing_checks.cpp study/scene_io.cpp study/scene.cpp
  core/validate.cpp)

declare -A dict=([packing_reader]=fuzz/packing.dict [scene_loader]=fuzz/scene.dict)
status=0
for target in packing_reader scene_loader; do
  echo "== building fuzz_$target" >&2
  "$cxx" "${flags[@]}" "fuzz/fuzz_$target.cpp" "${common[@]}" -ltomlplusplus -o "$out/fuzz_$target"
  mkdir -p "$out/corpus/$target" "$out/artifacts/$target"
  echo "== running fuzz_$target for ${seconds}s" >&2
  if ! "$out/fuzz_$target" "$out/corpus/$target" "fuzz/corpus/$target" -dict="${dict[$target]}" \
      -max_total_time="$seconds" -max_len=4096 -artifact_prefix="$out/artifacts/$target/" \
      -print_final_stats=1 2>"$out/fuzz_$target.log"; then
    echo "fuzz_$target FAILED; see $out/fuzz_$target.log and $out/artifacts/$target/" >&2
    status=1
  fi
  grep -E "stat::number_of_executed_units|Done [0-9]+ runs|ERROR|SUMMARY" "$out/fuzz_$target.log" >&2 || true
done

# The option parsing of the commands that move disks: their cmd_*.cpp files are compiled
# instrumented; the layers below them are linked from the normal build (build/, run the README
# build first), since the target only parses (the commands' callbacks are replaced by no-ops).
target=cli_options
lib=${SILO_BUILD:-build}
if [[ -f "$lib/study/libsilo_study.a" ]]; then
  echo "== building fuzz_$target" >&2
  "$cxx" "${flags[@]}" -fopenmp=libgomp fuzz/fuzz_cli_options.cpp apps/cmd_deposit.cpp apps/cmd_tap.cpp \
    apps/cmd_discharge.cpp apps/cmd_ensemble.cpp apps/cmd_discharge_ensemble.cpp apps/cli_util.cpp apps/progress.cpp \
    apps/stop_signal.cpp "$lib/study/libsilo_study.a" "$lib/plot/libsilo_plot.a" "$lib/analysis/libsilo_analysis.a" \
    "$lib/core/libsilo_core.a" "$lib/geometry/libsilo_geometry.a" $(pkg-config --libs cairo) -lgmp -lmpfr \
    -ltomlplusplus -lgomp -o "$out/fuzz_$target"
  mkdir -p "$out/corpus/$target" "$out/artifacts/$target"
  echo "== running fuzz_$target for ${seconds}s" >&2
  if ! "$out/fuzz_$target" "$out/corpus/$target" "fuzz/corpus/$target" -dict=fuzz/cli.dict \
      -max_total_time="$seconds" -max_len=1024 -artifact_prefix="$out/artifacts/$target/" \
      -print_final_stats=1 2>"$out/fuzz_$target.log"; then
    echo "fuzz_$target FAILED; see $out/fuzz_$target.log and $out/artifacts/$target/" >&2
    status=1
  fi
  grep -E "stat::number_of_executed_units|Done [0-9]+ runs|ERROR|SUMMARY" "$out/fuzz_$target.log" >&2 || true
else
  echo "== fuzz_$target skipped: no $lib/study/libsilo_study.a (build silo first)" >&2
fi
exit $status
