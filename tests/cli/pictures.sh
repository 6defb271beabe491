#!/bin/bash
# usage: pictures.sh HYFLUME SCRIPTS_DIR CASES_DIR
# The post-processing scripts on a short run of each solver: render_snapshots.py (the particles of
# an SPH run, the mesh fields of an FNPT run, a panel figure, --field speed) and plot_probes.py
# (probes and energy; FNPT: monitor.png) write their PNGs; a bad --box and a missing folder are
# refused with exit code 2 and a message, not a traceback.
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
echo "ok"
