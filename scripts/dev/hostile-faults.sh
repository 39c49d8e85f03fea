#!/usr/bin/env bash
# A hostile pass over the fault classes of docs/reliability.md ("Faults, round three"):
# ownership of files, resume integrity, limits at load, flags named in their messages.
# Each case runs the tool and checks its exit status, a piece of its message and, where it
# matters, that a file stayed as it was. Prints one line per failed case and a table of
# tried/passed counts per class.
#   bash scripts/dev/hostile-faults.sh build/bin/silo
set -u
SILO=$(readlink -f "${1:-build/bin/silo}")
SRC=$(cd "$(dirname "$0")/../.." && pwd)
W=$(mktemp -d /tmp/silo-hostile.XXXXXX)
trap 'rm -rf "$W"' EXIT
cd "$W"
declare -A tried passed
order=()

# check CLASS NAME RC SUBSTR -- CMD...: the command exits RC and its stderr holds SUBSTR.
check() {
  local class=$1 name=$2 rc=$3 sub=$4
  shift 5
  [[ -v "tried[$class]" ]] || { tried[$class]=0; passed[$class]=0; order+=("$class"); }
  tried[$class]=$((tried[$class] + 1))
  local err got
  err=$(timeout -s KILL 120 "$@" 2>&1 >/dev/null)
  got=$?
  if [[ $got == "$rc" && "$err" == *"$sub"* ]]; then
    passed[$class]=$((passed[$class] + 1))
  else
    echo "FAIL [$class] $name: exit $got (want $rc), stderr: ${err:0:300}"
  fi
}
# same FILE COPY: the file is byte for byte its copy (recorded as a case of CLASS).
same() {
  local class=$1 name=$2 a=$3 b=$4
  tried[$class]=$((tried[$class] + 1))
  if cmp -s "$a" "$b"; then passed[$class]=$((passed[$class] + 1)); else echo "FAIL [$class] $name: $a changed"; fi
}

sed 's/enabled = true/enabled = false/' "$SRC/data/scenes/tiny.toml" >tiny.toml
study() { rm -rf "$1"; "$SILO" run tiny.toml --out "$1" --quiet --threads 1 2>/dev/null; }
run() { "$SILO" run tiny.toml --out "$1" --quiet --threads 1; }

# ---- 1. ownership ------------------------------------------------------------------
C=ownership
mkdir -p foreign/sub && echo mine >foreign/notes.txt && cp foreign/notes.txt notes.ref
check $C "run into a foreign folder" 1 "holds files silo did not write (notes.txt, sub)" -- "$SILO" run tiny.toml --quiet --threads 1 --out foreign
same $C "the foreign file" foreign/notes.txt notes.ref
[[ ! -e foreign/scene.toml && ! -e foreign/.silo.lock ]] && { tried[$C]=$((tried[$C] + 1)); passed[$C]=$((passed[$C] + 1)); } || echo "FAIL [$C] refused run left files"
check $C "ensemble into a foreign folder" 1 "holds files silo did not write" -- "$SILO" ensemble --n 20 --width 5 --amplitude 1.5 --equilibration 1 --production 2 --save-every 1 --quiet --out foreign
"$SILO" deposit --n 20 --width 6 --seed 1 --quiet --out d.csv
check $C "discharge-ensemble into a foreign folder" 1 "holds files silo did not write" -- "$SILO" discharge-ensemble --in d.csv --aperture 2 --quiet --out foreign
study s1
mkdir -p s1/analysis && echo mine >s1/analysis/notes.txt
check $C "rerun with a user's file in analysis/" 0 "" -- "$SILO" run tiny.toml --quiet --threads 1 --out s1
same $C "analysis/notes.txt" s1/analysis/notes.txt notes.ref
host=$(hostname)
echo mine >"s1/ensembles/.x.tmp.$host.4194303.0"
check $C "rerun with a file named like a dead temporary" 0 "" -- "$SILO" run tiny.toml --quiet --threads 1 --out s1
same $C "the temporary-named file" "s1/ensembles/.x.tmp.$host.4194303.0" notes.ref
echo mine >outside.json && rm s1/summary.json && ln -s "$W/outside.json" s1/summary.json
check $C "a file linked out of the folder" 1 "leads out of the folder" -- "$SILO" run tiny.toml --quiet --threads 1 --out s1
same $C "the link's target" outside.json notes.ref
study s2 && mkdir outdir && mv s2/density outdir/density && ln -s "$W/outdir/density" s2/density
check $C "a subfolder linked out of the folder" 1 "leads out of the folder" -- "$SILO" run tiny.toml --quiet --threads 1 --out s2
study s3 && grep -v ' summary.json$' s3/.silo.files >rec && mv rec s3/.silo.files && echo mine >s3/summary.json
check $C "an unrecorded file at a study's name" 1 "a file silo did not write" -- "$SILO" run tiny.toml --quiet --threads 1 --out s3
same $C "the unrecorded file" s3/summary.json notes.ref
cp d.csv d.ref && ln d.csv hard.csv && ln -s d.csv soft.csv
check $C "view P --out P" 1 "is the input" -- "$SILO" view d.csv --out d.csv
check $C "view P --out hard link" 1 "is the input" -- "$SILO" view d.csv --out hard.csv
check $C "view P --out symlink" 1 "is the input" -- "$SILO" view d.csv --out soft.csv
check $C "tap --in P --out P" 1 "is the input" -- "$SILO" tap --in d.csv --amplitude 1.5 --taps 1 --quiet --out d.csv
check $C "discharge --in P --out P" 1 "is the input" -- "$SILO" discharge --in d.csv --aperture 2 --quiet --out hard.csv
cp d.csv e.dump && cp d.csv e.ref
check $C "export --out PREFIX of the input PREFIX.dump" 1 "is the input" -- "$SILO" export --in e.dump --out e
same $C "the export's input" e.dump e.ref
check $C "plot-packing --out P" 1 "is the input" -- "$SILO" plot-packing --in d.csv --out d.csv
check $C "analyze --out P" 1 "is the input" -- "$SILO" analyze --family rings --rho 1 --out d.csv d.csv
same $C "the input packing" d.csv d.ref
check $C "structure --out under an input" 0 "" -- "$SILO" structure --in d.csv --out st
rm -rf old && study old && rm old/.silo.files && mkdir -p old/analysis && echo mine >old/analysis/notes.txt
check $C "a study folder of an earlier version resumes" 0 "" -- "$SILO" run tiny.toml --quiet --threads 1 --out old
same $C "an earlier version's user file" old/analysis/notes.txt notes.ref
sed 's/seed = 7/seed = 8/' tiny.toml >other.toml && cp old/scene.toml scene.ref
check $C "another scene in an earlier version's folder" 1 "holds a run of another scene" -- "$SILO" run other.toml --out old --quiet
same $C "its scene.toml" old/scene.toml scene.ref

# ---- 2. resume integrity -----------------------------------------------------------
C=resume
edit() {  # edit FILE PYTHON-EXPRESSION-ON-s: rewrites the file with s changed
  python3 - "$1" "$2" <<'EOF'
import sys
p, e = sys.argv[1], sys.argv[2]
s = open(p).read()
s = eval(e)
open(p, 'w').write(s)
EOF
}
shift_disk() {  # shift_disk FILE K DELTA: disk K's x moved by DELTA
  python3 - "$1" "$2" "$3" <<'EOF'
import sys
p, k, d = sys.argv[1], int(sys.argv[2]), float(sys.argv[3])
L = open(p).read().split('\n')
i = [j for j, l in enumerate(L) if l and l[0].isdigit()][k]
f = L[i].split(','); f[1] = repr(float(f[1]) + d); L[i] = ','.join(f)
open(p, 'w').write('\n'.join(L))
EOF
}
r=resume
cases=(
  "checkpoint rng|ensembles/A1.5_r0/checkpoint.csv|edit FILE \"s.replace('# rng=', '# rng=0', 1)\""
  "checkpoint taps_done|ensembles/A1.5_r0/checkpoint.csv|edit FILE \"s.replace('# taps_done=6', '# taps_done=5')\""
  "checkpoint disk moved by 1e-3|ensembles/A1.5_r0/checkpoint.csv|shift_disk FILE 3 1e-3"
  "checkpoint disk moved by 1e-12|ensembles/A1.5_r0/checkpoint.csv|shift_disk FILE 7 1e-12"
  "chain phi_vs_tap.csv value|ensembles/A1.5_r0/phi_vs_tap.csv|edit FILE \"s.replace(',0.', ',0.9', 1)\""
  "chain phi_vs_tap.csv row dropped|ensembles/A1.5_r0/phi_vs_tap.csv|edit FILE \"s[:s.rstrip().rfind(chr(10))+1]\""
  "stored deposit disk moved|ensembles/A1.5_r0/deposit_000004.csv|shift_disk FILE 2 1e-7"
  "discharged packing disk moved by 1e-7|discharges/A1.5/deposit_000004.discharge-D2.5.packing|shift_disk FILE 5 1e-7"
  "discharged packing header changed|discharges/A1.5/deposit_000004.discharge-D2.5.packing|edit FILE \"s.replace('# silo-packing 1', '# silo-packing 1 ', 1)\""
  "a file truncated to nothing|ensembles/A1.5_r0/checkpoint.csv|edit FILE \"''\""
)
# Files a resume rebuilds from the others instead of reading: rewritten, never reused.
for c in "discharge manifest value|discharges/A1.5/discharge-D2.5.csv|edit FILE \"s.replace(',2.5,', ',2.50,', 1)\"" \
  "ensemble manifest value|ensembles/manifest.csv|edit FILE \"s.replace(',0.', ',0.1', 1)\"" \
  "chains.csv value|ensembles/chains.csv|edit FILE \"s.replace('1.5,0,', '1.5,0,1', 1)\"" \
  "summary.json value|summary.json|edit FILE \"s.replace('0.', '0.9', 1)\""; do
  IFS='|' read -r name file how <<<"$c"
  study "$r" && cp "$r/$file" kept
  eval "${how//FILE/$r/$file}"
  check $C "$name (rebuilt)" 0 "" -- "$SILO" run tiny.toml --quiet --threads 1 --out "$r"
  same $C "$name: rebuilt as it was" "$r/$file" kept
done
for c in "${cases[@]}"; do
  IFS='|' read -r name file how <<<"$c"
  study "$r"
  eval "${how//FILE/$r/$file}"
  check $C "$name" 1 "$r/$file: changed since silo wrote it" -- "$SILO" run tiny.toml --quiet --threads 1 --out "$r"
done
study "$r" && cp -a "$r" "$r.copy"
check $C "an unchanged folder resumes" 0 "" -- "$SILO" run tiny.toml --quiet --threads 1 --out "$r"
tried[$C]=$((tried[$C] + 1))
if diff -r "$r" "$r.copy" >/dev/null; then passed[$C]=$((passed[$C] + 1)); else echo "FAIL [$C] the resume changed files"; fi

# ---- 3. limits at load, by scene key ------------------------------------------------
C=load
scene() { sed "$1" tiny.toml >bad.toml; }
lcase() {
  scene "$1"
  rm -rf lo
  check $C "$1" 1 "$2" -- "$SILO" run bad.toml --out lo --quiet
  tried[$C]=$((tried[$C] + 1))
  if [[ ! -e lo ]]; then passed[$C]=$((passed[$C] + 1)); else echo "FAIL [$C] $1: refused scene left lo/"; fi
}
lcase 's/rho = 1.0/rho = 1e-9/' "analysis.rho = 1e-09 gives"
lcase 's/width = 6.0/width = 1e6/' "analysis.rho = 1 gives 5e+06 rings"
lcase 's/width = 6.0/width = 1e308/' "container.width = 1e+308 must be"
lcase 's/rho = 1.0/rho = 1.0\ncone_rho = 1e-9/' "analysis.cone_rho = 1e-09 gives"
lcase 's/rho = 1.0/rho = 1.0\nheight = 1e9/' "analysis.height = 1e+09 gives"
lcase 's/dtheta = \[10.0\]/dtheta = [10.0, 10.0]/' "analysis.dtheta[1] = 10 is listed twice"
lcase 's/dtheta = \[10.0\]/dtheta = [10.0, 20.0, 10.0]/' "analysis.dtheta[2] = 10 is listed twice"
lcase 's/aperture = 2.5/aperture = [2.5, 2.5]/' "container.aperture[1] = 2.5 is listed twice"
lcase 's/amplitudes = \[1.5\]/amplitudes = [1.5, 1.5]/' "tapping.amplitudes[1] = 1.5 is listed twice"
lcase 's/name = "tiny"/name = "ti\\u0000ny"/' 'run.name = "ti\0ny" must be usable'
lcase 's/name = "tiny"/name = "a\/b"/' 'run.name = "a/b" must be usable'
lcase 's/dtheta = \[10.0\]/dtheta = [7.0]/' "analysis.dtheta[0] = 7 must divide 180"
lcase 's/rho = 1.0/rho = 1.0\nfamilies = ["rings", "rings"]/' 'analysis.families[1] = "rings" is listed twice'
lcase 's/count = 40/count = 0/' "particles.count"
lcase 's/delta = 0.01/delta = 1e-300/' "deposition.delta"

# ---- 4. every message names the flag it is about -----------------------------------
C=flags
"$SILO" deposit --n 20 --width 6 --seed 1 --quiet --out p.csv
fcase() {  # fcase FLAG ARGS...: refused (1 or 2) with FLAG in the message
  local flag=$1
  shift
  [[ -v "tried[$C]" ]] || { tried[$C]=0; passed[$C]=0; order+=("$C"); }
  tried[$C]=$((tried[$C] + 1))
  local err got
  err=$(timeout -s KILL 60 "$SILO" "$@" 2>&1 >/dev/null)
  got=$?
  if [[ ($got == 1 || $got == 2) && "$err" == *"$flag"* ]]; then
    passed[$C]=$((passed[$C] + 1))
  else
    echo "FAIL [$C] silo $*: exit $got, message does not name $flag: ${err:0:300}"
  fi
}
fcase --n deposit --n 0 --width 6 --out q.csv
fcase --width deposit --n 10 --width -1 --out q.csv
fcase --width deposit --n 10 --width 1e308 --out q.csv
fcase --delta deposit --n 10 --width 6 --delta 0 --out q.csv
fcase --delta deposit --n 10 --width 6 --delta 1e-300 --out q.csv
fcase --fill-fraction deposit --n 10 --width 6 --fill-fraction 1e-308 --out q.csv
fcase --radius2 deposit --n 10 --width 6 --distribution bidisperse --radius2 1e-308 --out q.csv
fcase --sigma deposit --n 10 --width 6 --distribution gaussian --radius-min 0.4 --radius-max 0.6 --sigma 1e-300 --out q.csv
fcase --distribution deposit --n 10 --width 6 --distribution nonsense --out q.csv
fcase --out deposit --n 10 --width 6 --out ''
fcase --amplitude tap --in p.csv --amplitude 0.5 --taps 1 --out q.csv
fcase --amplitude tap --in p.csv --amplitude 1e9 --taps 1 --out q.csv
fcase --taps tap --in p.csv --amplitude 1.5 --taps -1 --out q.csv
fcase --mc-sweeps tap --in p.csv --amplitude 1.5 --taps 1 --mc-sweeps -1 --out q.csv
fcase --bulk-margin tap --in p.csv --amplitude 1.5 --taps 1 --bulk-margin -1 --out q.csv
fcase --aperture discharge --in p.csv --aperture 0 --out q.csv
fcase --aperture discharge --in p.csv --aperture 100 --out q.csv
fcase --delta discharge --in p.csv --aperture 2 --delta -1 --out q.csv
fcase --index discharge --in p.csv --aperture 2 --index nonsense --out q.csv
fcase --numeric discharge --in p.csv --aperture 2 --numeric nonsense --out q.csv
fcase --rho analyze --family rings --rho 0 --out q.csv p.csv
fcase --rho analyze --family rings --rho 1e-9 --out q.csv p.csv
fcase --dtheta analyze --family sectors --dtheta 7 --out q.csv p.csv
fcase --family analyze --family nonsense --out q.csv p.csv
fcase --height analyze --family rings --height -1 --out q.csv p.csv
fcase --aperture analyze --family column --aperture -1 --out q.csv p.csv
fcase --unit analyze --family rings --unit nonsense --out q.csv p.csv
fcase --production ensemble --n 20 --width 5 --amplitude 1.5 --equilibration 1 --production 0 --save-every 1 --out e
fcase --save-every ensemble --n 20 --width 5 --amplitude 1.5 --equilibration 1 --production 2 --save-every 3 --out e
fcase --amplitude ensemble --n 20 --width 5 --amplitude 0.9 --equilibration 1 --production 2 --save-every 1 --out e
fcase --replicas ensemble --n 20 --width 5 --amplitude 1.5 --replicas 0 --equilibration 1 --production 2 --save-every 1 --out e
fcase --aperture discharge-ensemble --in p.csv --aperture -2 --out de
fcase --bin-width discharge-ensemble --in p.csv --aperture 2 --bin-width 0 --out de
fcase --threads run tiny.toml --threads -1 --out r
fcase --threads run tiny.toml --threads 100000 --out r
fcase "no column 'nonsense'" stats --in p.csv --column nonsense
fcase --tolerance check --in p.csv --tolerance -1
fcase --unclog-amplitude avalanches --in p.csv --aperture 2 --unclog tap --unclog-amplitude 0.5 --out av
fcase --unclog avalanches --in p.csv --aperture 2 --unclog nonsense --out av
fcase --contact-tolerance structure --in p.csv --contact-tolerance -1 --out st2
fcase --format export --in p.csv --format nonsense --out x

echo
echo "| class | tried | passed |"
echo "|---|---:|---:|"
for c in "${order[@]}"; do echo "| $c | ${tried[$c]} | ${passed[$c]} |"; done
