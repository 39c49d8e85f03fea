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
for f in include/silo/core/deposition.h include/silo/geometry/spatial_index.h include/silo/analysis/packing_fraction.h \
         include/silo/study/pipeline.h include/silo/plot/plot.h \
         lib/cmake/silo/siloConfig.cmake lib/cmake/silo/siloTargets.cmake; do
  [[ -f "$work/prefix/$f" ]] || { echo "not installed: $f"; exit 1; }
done
# The engine's internals and the other internal headers are not installed; every
# header that is installed finds each of its includes of silo among the installed.
[[ ! -e "$work/prefix/include/silo/core/engine" ]] || { echo "installed: include/silo/core/engine"; exit 1; }
for f in core/mc_index.h geometry/cell_grid.h plot/png.h study/analysis_cache.h study/job_runner.h study/labels.h \
         study/report_values.h; do
  [[ ! -e "$work/prefix/include/silo/$f" ]] || { echo "installed: include/silo/$f"; exit 1; }
done
while read -r header; do
  while read -r included; do
    [[ -f "$work/prefix/include/silo/$included" ]] || { echo "$header includes $included, not installed"; exit 1; }
  done < <(sed -n 's/^#include "\(.*\)"$/\1/p' "$header")
done < <(find "$work/prefix/include/silo" -name '*.h')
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
# The Python module, when built, is installed as a package into the interpreter's
# site-packages folder under the prefix and imports from there alone.
python=$(sed -n 's/^SILO_PYTHON_EXECUTABLE:[A-Z]*=//p' "$build/CMakeCache.txt")
if [[ -f "$build/python/silo/__init__.py" ]]; then
  package=$(find "$work/prefix" -path '*-packages/silo/__init__.py' | head -1)
  [[ -n "$package" ]] || { echo "the Python module was not installed under the prefix"; exit 1; }
  for f in _scene.py __init__.pyi py.typed; do
    [[ -f "$(dirname "$package")/$f" ]] || { echo "not installed: silo/$f"; exit 1; }
  done
  site=$(dirname "$(dirname "$package")")
  (cd "$work" && PYTHONPATH="$site" "$python" -c "
import silo, sys
assert silo.__file__.startswith('$site'), silo.__file__
p = silo.deposit(150, 8.0, periodic=True)
assert silo.check(p)['valid']
scene = silo.Scene.from_dict({'container': {'width': 8.0}, 'particles': {'count': 30}, 'tapping': {'amplitudes': [1.5]}})
assert silo.Scene.from_toml(scene.to_toml()) == scene
print('installed python module:', silo.__file__)
")
fi
# A small study through silo::study: every stage runs, the summary is written,
# and a second run on the same folder resumes to the same summary.
out=$("$work/build/small_study" "$work/study" 2>"$work/study.log") || { cat "$work/study.log"; exit 1; }
echo "$out"
[[ $(grep -c "^A .* D 2.5: 3 deposits" <<<"$out") == 2 ]] || { echo "small study: expected 2 amplitudes x 3 deposits"; exit 1; }
[[ -f "$work/study/summary.json" && -f "$work/study/index.html" ]] || { echo "small study wrote no summary"; exit 1; }
cp "$work/study/summary.json" "$work/summary.first"
"$work/build/small_study" "$work/study" >/dev/null 2>&1
cmp -s "$work/summary.first" "$work/study/summary.json" || { echo "small study: resuming changed summary.json"; exit 1; }
echo "install example: ok"
