#!/usr/bin/env bash
# Installs silo from a build tree into a temporary prefix, builds examples/
# against the installed package only (CMAKE_PREFIX_PATH=<prefix>), runs the
# example and checks its output. Usage: test-install-example.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$(realpath "${1:?build dir}")
source=$(realpath "${2:?source dir}")
work=$(mktemp -d "${TMPDIR:-/tmp}/silo-install-example.XXXXXX")
trap 'rm -rf "$work"' EXIT

cmake --install "$build" --prefix "$work/prefix" >"$work/install.log"
for f in include/core/deposition.h include/geometry/spatial_index.h include/analysis/packing_fraction.h \
         lib/cmake/silo/siloConfig.cmake lib/cmake/silo/siloTargets.cmake; do
  [[ -f "$work/prefix/$f" ]] || { echo "not installed: $f"; exit 1; }
done
# The example must not see the source or build tree: copy it away.
cp -r "$source/examples" "$work/examples"
cmake -S "$work/examples" -B "$work/build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$work/prefix" \
  >"$work/configure.log" || { cat "$work/configure.log"; exit 1; }
cmake --build "$work/build" -j2 >"$work/build.log" || { cat "$work/build.log"; exit 1; }
if grep -q -F -e "$source/" -e "$build/" "$work/build/CMakeCache.txt"; then
  echo "the example's build refers to the silo source or build tree:"
  grep -F -e "$source/" -e "$build/" "$work/build/CMakeCache.txt"
  exit 1
fi
for mode in "" "--periodic"; do
  out=$("$work/build/custom_container" $mode --n 150)
  echo "$out"
  grep -q "^valid: yes$" <<<"$out" || { echo "example packing invalid ($mode)"; exit 1; }
  phi=$(sed -n 's/^packing fraction: //p' <<<"$out")
  awk -v p="$phi" 'BEGIN { exit !(p > 0.6 && p < 0.9) }' || { echo "packing fraction $phi out of range"; exit 1; }
done
echo "install example: ok"
