#!/usr/bin/env bash
# Builds the fuzz targets of fuzz/ through CMake (-DSILO_FUZZ=ON) in build-fuzz/
# with clang++ (libFuzzer, AddressSanitizer, UBSan, the libraries instrumented for
# coverage) and runs each for SECONDS (default 60). Without a clang that has
# libFuzzer, the same targets are corpus replay drivers and are run once over the
# corpus. The committed seeds in fuzz/corpus/<target>/ are read, never written;
# new inputs go to build-fuzz/corpus/<target>/, crashes to build-fuzz/artifacts/<target>/.
#   scripts/fuzz.sh [SECONDS]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
out=build-fuzz
cxx=${CXX_FUZZ:-clang++}
cmake -S . -B "$out" -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSILO_FUZZ=ON \
  -DSILO_BUILD_TESTS=OFF -DSILO_BUILD_BENCHMARKS=OFF >"$out.configure.log"
cmake --build "$out" -j2 --target fuzz_packing_reader
cmake --build "$out" -j2 --target fuzz_scene_loader
cmake --build "$out" -j2 --target fuzz_cli_options

declare -A dict=([packing_reader]=fuzz/packing.dict [scene_loader]=fuzz/scene.dict [cli_options]=fuzz/cli.dict)
status=0
for target in packing_reader scene_loader cli_options; do
  mkdir -p "$out/corpus/$target" "$out/artifacts/$target"
  echo "== running fuzz_$target for ${seconds}s" >&2
  if ! "$out/bin/fuzz_$target" "$out/corpus/$target" "fuzz/corpus/$target" -dict="${dict[$target]}" \
      -max_total_time="$seconds" -max_len=4096 -artifact_prefix="$out/artifacts/$target/" \
      -print_final_stats=1 2>"$out/fuzz_$target.log"; then
    echo "fuzz_$target FAILED; see $out/fuzz_$target.log and $out/artifacts/$target/" >&2
    status=1
  fi
  grep -E "stat::number_of_executed_units|Done [0-9]+ runs|replayed|ERROR|SUMMARY" "$out/fuzz_$target.log" >&2 || true
done

exit $status
