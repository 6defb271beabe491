#!/bin/bash
# usage: checkpoint_resume.sh HYFLUME CASE_DIR
# Checkpoints and --resume (Time/Checkpoint interval): the tiny dam break run to 0.3 s in one go,
# and run to 0.2 s, then resumed to 0.3 s after the rows and a snapshot of a run killed past its
# checkpoint were added to its folder: probes.csv byte for byte the same as the one-go run's, the
# same snapshot times; a run killed with SIGKILL and resumed; a spilled drop (gaps in the ids).
# Then the refusals (exit code 2, nothing of the folder lost): a resumed run
# with another parameter, with an end time not after the checkpoint, without a checkpoint, and
# from a damaged one;
# a new run over a checkpoint (no --resume) is refused; without it, it removes the old snapshots.
set -u
hyflume="$1"; cases="$2"
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
run() { "$hyflume" run "$cases/tiny_dambreak.prm" --threads 2 --set "Time/Checkpoint interval=0.1" "$@"; }

run --out "$work/ref" --set "Time/End time=0.3" > "$work/ref.log" 2>&1 || fail "one-go run exited $?"
run --out "$work/split" --set "Time/End time=0.2" > "$work/s1.log" 2>&1 || fail "first part exited $?"
[ -f "$work/split/checkpoint.h5" ] || fail "no checkpoint.h5 after the first part"
# What a run killed after its checkpoint at 0.2 s leaves: rows and a snapshot past it.
tail -n +"$(($(wc -l < "$work/split/probes.csv") + 1))" "$work/ref/probes.csv" | head -3 >> "$work/split/probes.csv"
last=$(ls "$work/split/snapshots" | tail -1)
cp "$work/ref/snapshots/particles_000011.h5" "$work/split/snapshots/particles_0000$(printf %02d $((10#${last:10:6} + 1))).h5"
run --out "$work/split" --set "Time/End time=0.3" --resume > "$work/s2.log" 2>&1 || fail "resumed run exited $?"
grep -q "resumed from" "$work/s2.log" || fail "the log does not say it resumed"
cmp "$work/ref/probes.csv" "$work/split/probes.csv" || fail "probes.csv of the resumed run differs from the one-go run's"
diff <(grep -o 'Time Value="[^"]*"' "$work/ref/particles.xdmf") <(grep -o 'Time Value="[^"]*"' "$work/split/particles.xdmf") \
  || fail "snapshot times differ"
[ "$(ls "$work/ref/snapshots" | wc -l)" = "$(ls "$work/split/snapshots" | wc -l)" ] || fail "snapshot counts differ"
/usr/bin/python3 -c "
import json, sys
r = json.load(open('$work/split/run.json'))
assert r['status'] == 'ok' and abs(r['resumed_from']['time'] - 0.2) < 0.01, r.get('resumed_from')
assert r['steps'] == json.load(open('$work/ref/run.json'))['steps']
" || fail "run.json of the resumed run"

# A run killed with SIGKILL some time after its first checkpoint (probes every 2 ms, so that rows
# past the checkpoint are in flight), resumed: the same probes.csv as the run without the kill.
run --out "$work/ref5" --set "Time/End time=5" --set "Time/Checkpoint interval=0.5" --set "Time/Probe interval=0.002" \
  --set "Time/Snapshot interval=0" > "$work/ref5.log" 2>&1 || fail "one-go run to 5 s exited $?"
run --out "$work/killed" --set "Time/End time=4" --set "Time/Checkpoint interval=0.5" --set "Time/Probe interval=0.002" \
  --set "Time/Snapshot interval=0" > "$work/killed.log" 2>&1 &
pid=$!
for _ in $(seq 200); do [ -e "$work/killed/checkpoint.h5" ] && break; sleep 0.05; done
sleep 0.3
kill -KILL $pid 2> /dev/null; wait $pid 2> /dev/null
run --out "$work/killed" --set "Time/End time=5" --set "Time/Checkpoint interval=0.5" --set "Time/Probe interval=0.002" \
  --set "Time/Snapshot interval=0" --resume > "$work/killed2.log" 2>&1 || fail "resume after SIGKILL exited $?: $(cat "$work/killed2.log")"
cmp "$work/ref5/probes.csv" "$work/killed/probes.csv" || fail "probes.csv after SIGKILL and resume differs from the one-go run's"

# Resumed without an interval of its own, a run still brings the checkpoint up to its end: a
# second resume goes on from there and keeps the rows of the first (the same probes.csv as the
# one-go run to 0.3 s).
run --out "$work/noint" --set "Time/End time=0.1" > "$work/noint.log" 2>&1 || fail "first part to 0.1 s exited $?"
"$hyflume" run "$cases/tiny_dambreak.prm" --threads 2 --out "$work/noint" --set "Time/End time=0.2" --resume \
  > "$work/noint2.log" 2>&1 || fail "resume to 0.2 s without an interval exited $?"
grep -q "no checkpoints along the way" "$work/noint2.log" || fail "the resume without an interval does not say so"
/usr/bin/python3 -c "
import json
assert any('no checkpoints along the way' in n for n in json.load(open('$work/noint/run.json'))['notes'])
" || fail "run.json of the resume without an interval does not note it"
run --out "$work/noint" --set "Time/End time=0.3" --resume > "$work/noint3.log" 2>&1 || fail "second resume exited $?"
grep -q "at t = 0.2" "$work/noint3.log" || fail "the second resume did not go on from 0.2 s: $(grep resumed "$work/noint3.log")"
cmp "$work/ref/probes.csv" "$work/noint/probes.csv" || fail "two resumes, the first without an interval: probes.csv differs"

# A new SPH run in the folder of an FNPT run (it holds run.json): the FNPT snapshots, their index
# and steps.csv go; in a folder that is not a run's (no run.json), nothing goes.
mkdir -p "$work/was_fnpt/snapshots" "$work/not_a_run/snapshots"
for d in was_fnpt not_a_run; do
  for f in snapshots/fnpt_000000.h5 fields.xdmf steps.csv; do echo old > "$work/$d/$f"; done
done
echo '{}' > "$work/was_fnpt/run.json"
for d in was_fnpt not_a_run; do
  "$hyflume" run "$cases/tiny_dambreak.prm" --threads 2 --out "$work/$d" --set "Time/End time=0.05" > "$work/$d.log" 2>&1 \
    || fail "SPH run into $d exited $?"
done
for f in snapshots/fnpt_000000.h5 fields.xdmf steps.csv; do
  [ ! -e "$work/was_fnpt/$f" ] || fail "a new run kept the earlier FNPT run's $f"
  [ -e "$work/not_a_run/$f" ] || fail "a new run removed $f from a folder that was no run's"
done

# A drop thrown over the rim of an open tank with a pool in it: taken out before the first
# checkpoint (gaps in the particle ids), with dummy and with ghost walls; resumed, the same probes.csv.
for walls in dummy ghost; do
  drop() { "$hyflume" run "$cases/spilled_drop.prm" --threads 2 --set "Time/Checkpoint interval=0.1" \
             --set "SPH/Wall model=$walls" --set "Geometry/Fluid/Blocks=0.9, 0.7, 1.1, 0.8; 0, 0, 1.6, 0.2" \
             --set "Geometry/Fluid/Initial velocity=z > 0.5 ? 8 : 0; z > 0.5 ? 8 : 0" "$@"; }
  drop --out "$work/drop_ref_$walls" > "$work/drop.log" 2>&1 || fail "spilled drop ($walls) exited $?"
  grep -q "spilled" "$work/drop_ref_$walls/log.txt" || fail "the drop ($walls) spilled nothing before its checkpoint"
  drop --out "$work/drop_$walls" --set "Time/End time=0.2" > "$work/drop.log" 2>&1 || fail "first part of the drop ($walls) exited $?"
  drop --out "$work/drop_$walls" --resume > "$work/drop.log" 2>&1 || fail "resumed drop ($walls) exited $?: $(cat "$work/drop.log")"
  cmp "$work/drop_ref_$walls/probes.csv" "$work/drop_$walls/probes.csv" || fail "resumed spilled drop ($walls): probes.csv differs"
done

# Refusals: exit code 2, a message naming the entry, the folder as it was.
cp "$work/split/probes.csv" "$work/probes.before"
expect_refused() { # what the message must name, then the run's arguments
  local name="$1"; shift
  run "$@" > "$work/refused.log" 2>&1; local rc=$?
  [ $rc -eq 2 ] || fail "resume with $* exited $rc, expected 2"
  grep -q "$name" "$work/refused.log" || fail "message does not name $name: $(cat "$work/refused.log")"
}
expect_refused "SPH/Particle spacing" --out "$work/split" --set "Time/End time=0.4" --set "SPH/Particle spacing=0.03" --resume
expect_refused "Time/End time" --out "$work/split" --set "Time/End time=0.25" --resume
cmp "$work/probes.before" "$work/split/probes.csv" || fail "a refused resume changed probes.csv"
expect_refused "checkpoint" --out "$work/none" --set "Time/End time=0.4" --resume
expect_refused "\-\-out" --set "Time/End time=0.4" --resume
mv "$work/split/probes.csv" "$work/probes.moved"
expect_refused "probes.csv" --out "$work/split" --set "Time/End time=0.4" --resume
mv "$work/probes.moved" "$work/split/probes.csv"
# A damaged checkpoint is refused, not resumed into a wrong state: a flipped bit in a dataset's
# data (HDF5's Fletcher-32 checksum), one in an object header (the checksum of the file format's
# metadata), and a file cut short. Each message names the checkpoint and says it is damaged.
cp "$work/split/checkpoint.h5" "$work/checkpoint.intact"
for where in data header cut; do
  /usr/bin/python3 - "$work/split/checkpoint.h5" "$where" <<'PY' || fail "cannot damage the checkpoint ($where)"
import sys, h5py
path, where = sys.argv[1], sys.argv[2]
with h5py.File(path, "r") as f:
    x = f["arrays/x"]
    assert x.fletcher32, "arrays/x carries no checksum"
    offset = {"data": x.id.get_chunk_info(0).byte_offset + 100, "header": h5py.h5o.get_info(x.id).addr + 20}.get(where)
b = bytearray(open(path, "rb").read())
if where == "cut":
    b = b[: len(b) // 2]
else:
    b[offset] ^= 0x40
open(path, "wb").write(b)
PY
  expect_refused "checkpoint '$work/split/checkpoint.h5'.*damaged" --out "$work/split" --set "Time/End time=0.4" --resume
  cp "$work/checkpoint.intact" "$work/split/checkpoint.h5"
done
/usr/bin/python3 -c "import json; assert json.load(open('$work/split/run.json'))['status'] == 'ok'" \
  || fail "a refused resume rewrote run.json"
[ ! -e "$work/none" ] || fail "a refused resume created its output folder"
# A new run (no --resume) in that folder is refused while it holds a checkpoint; without the
# checkpoint it starts afresh and the old snapshots go.
"$hyflume" run "$cases/tiny_dambreak.prm" --threads 2 --out "$work/split" > "$work/fresh.log" 2>&1
[ $? -eq 2 ] && grep -q "resume" "$work/fresh.log" || fail "a new run over a checkpoint was not refused: $(cat "$work/fresh.log")"
cmp "$work/probes.before" "$work/split/probes.csv" || fail "the refused new run changed probes.csv"
rm "$work/split/checkpoint.h5"
"$hyflume" run "$cases/tiny_dambreak.prm" --threads 2 --out "$work/split" > "$work/fresh.log" 2>&1 || fail "fresh run exited $?"
[ "$(ls "$work/split/snapshots" | wc -l)" = "$(grep -c 'Time Value' "$work/split/particles.xdmf")" ] \
  || fail "a new run kept snapshot files of the old one"
echo "ok"
