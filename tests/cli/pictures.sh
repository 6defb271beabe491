#!/bin/bash
# usage: pictures.sh HYFLUME SCRIPTS_DIR CASES_DIR
# The post-processing scripts on a short run of each solver: render_snapshots.py (the particles of
# an SPH run, the mesh fields of an FNPT run, a panel figure, --field speed) and plot_probes.py
# (probes and energy; FNPT: monitor.png) write their PNGs; bad input (a bad --box, a missing
# folder, ...) is refused with exit code 2 and a message, not a traceback; a run cut mid-row and
# mid-snapshot is drawn up to the cut; spectrum.py takes a column with dry (nan) samples.
set -u
hyflume="$1"; scripts="$2"; cases="$3"
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
py() { /usr/bin/python3 "$@"; }
"$hyflume" run "$cases/tiny_dambreak.prm" --threads 1 --out "$work/sph" --set "Time/Snapshot interval=0.025" > /dev/null 2>&1 \
  || fail "SPH run exited $?"
"$hyflume" run fnpt_flume_regular --threads 1 --out "$work/fnpt" --set "FNPT/Mesh/Cells along x=60" \
  --set "FNPT/Mesh/Cells along z=4" --set "Time/End time=2" --set "Time/Snapshot interval=1" > /dev/null 2>&1 || fail "FNPT run exited $?"
for run in sph fnpt; do
  py "$scripts/render_snapshots.py" "$work/$run" --times 0,0.05 > "$work/$run-r.log" 2>&1 || fail "render_snapshots.py on $run: $(tail -3 "$work/$run-r.log")"
  py "$scripts/render_snapshots.py" "$work/$run" --field speed --times 0.05 --no-series > "$work/$run-s.log" 2>&1 || fail "render_snapshots.py --field speed on $run: $(tail -3 "$work/$run-s.log")"
  py "$scripts/plot_probes.py" "$work/$run" > "$work/$run-p.log" 2>&1 || fail "plot_probes.py on $run: $(tail -3 "$work/$run-p.log")"
  for f in snapshots.png probes.png energy.png; do
    [ -s "$work/$run/pictures/$f" ] || fail "$run: no pictures/$f ($(ls "$work/$run/pictures"))"
  done
  [ -s "$work/$run/pictures/snapshots_speed.png" ] || fail "$run: no --field speed picture ($(ls "$work/$run/pictures"))"
done
[ -s "$work/fnpt/pictures/monitor.png" ] || fail "fnpt: no pictures/monitor.png"
py "$scripts/render_snapshots.py" "$work/sph" --box 0,1 > "$work/box.log" 2>&1; rc=$?
[ $rc -eq 2 ] && grep -q "argument --box: expects" "$work/box.log" && ! grep -q Traceback "$work/box.log" || fail "a bad --box: exit $rc, $(cat "$work/box.log")"
py "$scripts/plot_probes.py" "$work/none" > "$work/none.log" 2>&1; rc=$?
[ $rc -eq 2 ] && ! grep -q Traceback "$work/none.log" || fail "a missing folder: exit $rc, $(cat "$work/none.log")"
# More bad input, each refused with exit 2 and a message (no traceback): spectrum.py with a window
# that ends before it starts, a column the run does not have, a folder that is no run's; an output
# folder that is a file; render_snapshots.py with a negative --pmax, --no-series without --times.
refused() { # what the message must say, then the script and its arguments
  local expected="$1"; shift
  py "$@" > "$work/refused.log" 2>&1; local rc=$?
  [ $rc -eq 2 ] && grep -qF -- "$expected" "$work/refused.log" && ! grep -q Traceback "$work/refused.log" \
    || fail "$*: exit $rc, $(cat "$work/refused.log")"
}
refused "is not before --to" "$scripts/spectrum.py" "$work/fnpt" x3h --from 2 --to 1
refused "has no column nosuch; allowed:" "$scripts/spectrum.py" "$work/fnpt" nosuch
refused "holds no probes.csv" "$scripts/spectrum.py" "$work/none" x3h
refused "is a file" "$scripts/plot_probes.py" "$work/sph" --out "$work/sph/probes.csv"
refused "allowed: a positive maximum" "$scripts/render_snapshots.py" "$work/sph" --pmax -3
refused "needs --times" "$scripts/render_snapshots.py" "$work/sph" --no-series
# A run killed mid-row and mid-snapshot: the cut row is dropped and the cut snapshot left out,
# each with a warning; the pictures of the rest are drawn.
cp -r "$work/sph" "$work/cut"
rm -rf "$work/cut/pictures"
printf '0.99,1' >> "$work/cut/probes.csv"
last=$(ls "$work/cut/snapshots"/*.h5 | tail -1); head -c 4000 "$last" > "$work/x.h5" && mv "$work/x.h5" "$last"
py "$scripts/plot_probes.py" "$work/cut" > "$work/cut-p.log" 2>&1 && grep -q "last row has 2 of" "$work/cut-p.log" \
  || fail "plot_probes.py on a cut probes.csv: $(cat "$work/cut-p.log")"
py "$scripts/render_snapshots.py" "$work/cut" > "$work/cut-r.log" 2>&1 && grep -q "left out" "$work/cut-r.log" \
  || fail "render_snapshots.py with a cut snapshot: $(cat "$work/cut-r.log")"
[ -s "$work/cut/pictures/probes.png" ] && [ "$(ls "$work/cut/pictures"/snapshot_*.png | wc -l)" -eq "$(($(ls "$work/cut/snapshots" | wc -l) - 1))" ] \
  || fail "the pictures of the cut run: $(ls "$work/cut/pictures")"
# spectrum.py of a column that is dry (nan) at first beside one that is not: one grid, both spectra.
cp -r "$work/fnpt" "$work/dry"
py - "$work/dry/probes.csv" <<'PY'
import sys
rows = open(sys.argv[1]).read().splitlines()
head = rows[0].split(",")
k = head.index("x3h")
out = [",".join(head + ["dryfirst"])]
for i, r in enumerate(rows[1:]):
    c = r.split(",")
    out.append(",".join(c + ["nan" if i < len(rows) // 3 else c[k]]))
open(sys.argv[1], "w").write("\n".join(out) + "\n")
PY
py "$scripts/spectrum.py" "$work/dry" x3h dryfirst > "$work/sp.log" 2>&1 && grep -q "nan samples (dry)" "$work/sp.log" \
  && [ "$(head -2 "$work/dry/spectrum.csv" | tail -1)" = "omega,x3h,dryfirst" ] \
  && py -c "import numpy as np, sys; d = np.loadtxt(sys.argv[1], delimiter=',', comments='#', skiprows=2); assert np.isfinite(d).all() and d[:, 2].max() > 0" \
       "$work/dry/spectrum.csv" || fail "spectrum.py with a dry column: $(cat "$work/sp.log")"
echo "ok"
