#!/usr/bin/env bash
# End-to-end tests of `mpirun -n K silo ...` (docs/cluster.md), run by ctest:
#   identity  a small scene (2 amplitudes x 3 replicas) on 2, 3, 4 ranks gives the files of a
#             one-process run, byte for byte (timing fields aside), for other thread counts too;
#             `silo ensemble` and `silo discharge-ensemble` likewise.
#   kill      one rank is killed (SIGKILL) mid-run: the job exits non-zero without hanging;
#             the same command resumes and ends with the one-process files.
#   failure   a unit that fails on some rank: the job exits non-zero with that rank's message.
#   sequence  discharge.mode = "sequence" (sequences of avalanches as units): 1 and 2 ranks give
#             the files of a one-process run, byte for byte.
#   sweep     a scene with [[sweep]] tables on 3 ranks gives the files of a one-process run.
# Usage: test_mpi_run.sh identity|kill|failure|sequence|sweep SILO MPIEXEC SOURCE_DIR WORK_DIR
set -euo pipefail
what=$1 silo=$2 mpiexec=$3 src=$4 work=$5
rm -rf "$work" && mkdir -p "$work"
mpirun() { timeout 120 "$mpiexec" --allow-run-as-root --oversubscribe "$@"; }
fail() { echo "FAIL: $*" >&2; exit 1; }

# The tiny scene with two amplitudes, three replicas and the structure stage.
scene=$work/scene.toml
sed -e 's/^amplitudes = .*/amplitudes = [1.5, 2.0]/' -e 's/^save_every = 2/save_every = 2\nreplicas = 3/' \
  "$src/data/scenes/tiny.toml" > "$scene"
printf '\n[structure]\nlocal_phi_bins = 20\n' >> "$scene"  # every analysis unit's result is compared
grep -q '^replicas = 3' "$scene" || fail "could not make the test scene"

# Every file of two folders, byte for byte; index.html and summary.json carry no
# timing fields (the run's time goes to stderr only), so nothing is excluded. The
# manifests name files relative to their folder, so folders of other names compare.
same_tree() {
  local a=$1 b=$2
  diff -r -q "$a" "$b" > "$work/diff.txt" || { cat "$work/diff.txt" >&2; fail "$a and $b differ"; }
  local n; n=$(find "$a" -type f | wc -l)
  [ "$n" -gt 50 ] || fail "$a has only $n files"
}

case $what in
identity)
  mkdir -p "$work/one" "$work/three" "$work/two"
  (cd "$work/one" && "$silo" run "$scene" --out run --quiet --threads 2)
  (cd "$work/three" && mpirun -n 3 "$silo" run "$scene" --out run --quiet --threads 1)
  same_tree "$work/one/run" "$work/three/run"
  (cd "$work/two" && mpirun -n 2 "$silo" run "$scene" --out run --quiet --threads 2)
  same_tree "$work/one/run" "$work/two/run"
  mpirun -n 4 "$silo" run "$scene" --out "$work/four-ranks" --quiet --threads 1  # another name, absolute
  same_tree "$work/one/run" "$work/four-ranks"
  # A rerun on a finished folder changes nothing; another scene is refused.
  (cd "$work/three" && mpirun -n 3 "$silo" run "$scene" --out run --quiet --threads 1)
  same_tree "$work/one/run" "$work/three/run"
  sed 's/^seed = 7/seed = 8/' "$scene" > "$work/other.toml"
  if mpirun -n 3 "$silo" run "$work/other.toml" --out "$work/three/run" --quiet 2> "$work/err.txt"; then
    fail "another scene was accepted"
  fi
  grep -q "holds a run of another scene" "$work/err.txt" || { cat "$work/err.txt"; fail "no refusal message"; }
  [ "$(grep -c 'holds a run of another scene' "$work/err.txt")" -eq 1 ] || fail "the refusal is printed more than once"
  # silo ensemble and silo discharge-ensemble.
  args=(ensemble --n 30 --width 6 --amplitude 1.5 --amplitude 2.5 --replicas 3 --equilibration 2
        --production 4 --save-every 2 --mc-sweeps 5 --seed 3 --quiet)
  "$silo" "${args[@]}" --out "$work/ens1" > "$work/ens1.json"
  mpirun -n 3 "$silo" "${args[@]}" --out "$work/ens3" --threads 1 > "$work/ens3.json"
  diff -r -q "$work/ens1" "$work/ens3" || fail "ensemble folders differ"
  sed "s|$work/ens1|X|" "$work/ens1.json" > "$work/a.json"; sed "s|$work/ens3|X|" "$work/ens3.json" > "$work/b.json"
  cmp -s "$work/a.json" "$work/b.json" || fail "ensemble JSON differs"
  dargs=(discharge-ensemble --aperture 2.5 --seed 4 --quiet)
  (cd "$work/ens1" && "$silo" "${dargs[@]}" --manifest manifest.csv --out "$work/dis1" > "$work/dis1.json")
  (cd "$work/ens1" && mpirun -n 3 "$silo" "${dargs[@]}" --manifest manifest.csv --out "$work/dis3" --threads 1 \
     > "$work/dis3.json")
  diff -r -q "$work/dis1" "$work/dis3" || fail "discharge folders differ"
  [ "$(find "$work/dis3" -name '*.packing' | wc -l)" -eq 12 ] || fail "not 12 discharges"
  sed "s|dis1|X|" "$work/dis1.json" > "$work/a.json"; sed "s|dis3|X|" "$work/dis3.json" > "$work/b.json"
  cmp -s "$work/a.json" "$work/b.json" || fail "discharge JSON differs"
  ;;
sweep)
  # A sweep of two points (study/sweep.h): its units spread over ranks like a study's.
  cp "$scene" "$work/sweep.toml"
  printf '\n[[sweep]]\nkey = "particles.count"\nvalues = [40, 48]\n' >> "$work/sweep.toml"
  mkdir -p "$work/one" "$work/three"
  (cd "$work/one" && "$silo" run "$work/sweep.toml" --out run --quiet --threads 2)
  (cd "$work/three" && mpirun -n 3 "$silo" run "$work/sweep.toml" --out run --quiet --threads 1)
  same_tree "$work/one/run" "$work/three/run"
  [ -f "$work/three/run/points/count=48/summary.json" ] || fail "no point folder"
  ;;
kill)
  # A longer scene, so that the job is still running when a rank is killed (without the
  # structure stage, which the identity test covers).
  sed -e 's/^count = 40/count = 120/' -e 's/^production_taps = 4/production_taps = 40/' \
    -e 's/^width = 6.0/width = 10.0/' -e '/^\[structure\]/,$d' "$scene" > "$work/long.toml"
  mkdir -p "$work/one" "$work/three"
  (cd "$work/one" && "$silo" run "$work/long.toml" --out run --quiet --threads 2)
  cd "$work/three"
  "$mpiexec" --allow-run-as-root --oversubscribe -n 3 "$silo" run "$work/long.toml" --out run --quiet \
    --threads 1 2> "$work/err.txt" &
  job=$!
  # Wait until a chain stored a deposit, then kill one rank (a child of mpirun).
  for _ in $(seq 600); do
    compgen -G "$work/three/run/ensembles/A*_r*/deposit_*.csv" > /dev/null && break
    sleep 0.05
  done
  ranks=$(pgrep -P "$job" -f "silo run" || true)
  [ -n "$ranks" ] || fail "no rank to kill (the job ended too early?)"
  victim=$(echo "$ranks" | tail -n 1)
  kill -9 "$victim"
  status=0
  timeout 60 tail --pid="$job" -f /dev/null || fail "the job hangs after a rank was killed"
  wait "$job" || status=$?
  [ "$status" -ne 0 ] || fail "the job exited 0 after a rank was killed"
  [ ! -e "$work/three/run/summary.json" ] || fail "the killed job wrote a summary"
  # Resume: the same command finishes the job, with the one-process files.
  mpirun -n 3 "$silo" run "$work/long.toml" --out run --quiet --threads 1
  same_tree "$work/one/run" "$work/three/run"
  ;;
failure)
  "$silo" ensemble --n 30 --width 6 --amplitude 1.5 --replicas 2 --equilibration 1 --production 4 --save-every 1 \
    --mc-sweeps 2 --quiet --out "$work/ens" > /dev/null
  echo "not a packing" > "$work/ens/A1.5_r1/deposit_000003.csv"
  status=0
  (cd "$work/ens" && mpirun -n 3 "$silo" discharge-ensemble --manifest manifest.csv --aperture 2.5 --threads 1 \
     --quiet --out "$work/dis") > /dev/null 2> "$work/err.txt" || status=$?
  cat "$work/err.txt"
  [ "$status" -ne 0 ] || fail "a failed unit gave exit 0"
  grep -Eq "^silo: rank [0-9]+, discharge .*deposit_000003.csv: .*deposit_000003.csv" "$work/err.txt" ||
    fail "no one-line message naming the rank and the file"
  [ "$(grep -c '^silo:' "$work/err.txt")" -eq 1 ] || fail "more than one error line"
  [ ! -e "$work/dis/discharge-D2.5.csv" ] || fail "a manifest was written despite the failure"
  ;;
sequence)
  sed -e 's/^aperture = 2.5/aperture = [1.6, 2.0, 2.5]/' -e 's/^\[particles\]/[discharge]\nmode = "sequence"\nmax_avalanches = 4\n\n[particles]/' \
    -e '/^\[structure\]/,$d' "$scene" > "$work/seq.toml"
  grep -q '^mode = "sequence"' "$work/seq.toml" || fail "could not make the sequence scene"
  mkdir -p "$work/one" "$work/n1" "$work/n2"
  (cd "$work/one" && "$silo" run "$work/seq.toml" --out run --quiet --threads 1)
  (cd "$work/n1" && mpirun -n 1 "$silo" run "$work/seq.toml" --out run --quiet --threads 2)
  same_tree "$work/one/run" "$work/n1/run"
  (cd "$work/n2" && mpirun -n 2 "$silo" run "$work/seq.toml" --out run --quiet --threads 1)
  same_tree "$work/one/run" "$work/n2/run"
  [ "$(find "$work/n2/run/sequences" -name avalanches.csv | wc -l)" -eq 36 ] || fail "not 36 sequences"
  ;;
*) fail "unknown test $what" ;;
esac
echo "ok: $what"
