#!/bin/bash
# usage: fnpt_checkpoint_resume.sh HYFLUME CASES_DIR
# Checkpoints and --resume of FNPT runs (Time/Checkpoint interval): each set-up is run in one go
# and in two parts, the second resumed from the first's checkpoint, and probes.csv and steps.csv
# must be byte for byte the same, the last checkpoints' arrays and scalars equal to the bit, the
# field snapshots the same times and values, and the run's sums in run.json (monitor,
# conservation, steps) the same:
#  - the piston flume (cases/fnpt_flume_regular.prm, coarse) with the paddle on its moving
#    position and the factorisation kept for 3 stages, in a folder an older run had left its
#    snapshots in, after rows (one cut off) and a field snapshot of a run killed past its
#    checkpoint were added;
#  - the same with the ABM4 integrator (its history of rates);
#  - the solitary wave on the slope (cases/fnpt_breaking.prm), split after the monitor's first
#    warning and before the predicted breaking that stops it (exit 3 either way, the same breaking);
#  - two MPI ranks, distributed mesh, CG + AMG warm-started (the ranks leave no scratch folder);
#  - a run stopped by SIGTERM (exit 143, a checkpoint at the stop) and resumed: with the default
#    direct solver a checkpoint changes nothing, so it matches the run that was not stopped;
#  - a new run in a folder where earlier runs of either solver left snapshots: they go.
# Then the refusals (exit 2, the entry named, every file of the folder as it was): another mesh,
# an end time not after the checkpoint, steps.csv missing, and another mesh on two MPI ranks
# (both ranks stop).
set -u
hyflume="$1"; cases="$2"
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
coarse=(--set "FNPT/Mesh/Cells along x=60" --set "FNPT/Mesh/Cells along z=4")

same_run() { # one-go and split folders: the same files and sums
  local a="$1" b="$2"
  cmp "$a/probes.csv" "$b/probes.csv" || fail "$b: probes.csv differs from the one-go run's"
  cmp "$a/steps.csv" "$b/steps.csv" || fail "$b: steps.csv differs from the one-go run's"
  diff <(grep -so 'Time Value="[^"]*"' "$a/fields.xdmf") <(grep -so 'Time Value="[^"]*"' "$b/fields.xdmf") \
    || fail "$b: snapshot times differ"
  /usr/bin/python3 -c "
import glob, json, os, sys
import h5py, numpy as np
a, b = sys.argv[1:]
ja, jb = (json.load(open(f + '/run.json')) for f in (a, b))
for key in ('monitor', 'conservation', 'steps', 'status', 'breaking', 'snapshots', 'simulated_time'):
    assert ja[key] == jb[key], (key, ja[key], jb[key])
assert 'resumed_from' in jb and 'resumed_from' not in ja
def same(fa, fb, groups):
    for g in groups:
        assert sorted(fa[g].keys()) == sorted(fb[g].keys()), (g, fa[g].keys(), fb[g].keys())
        for k in fa[g]:
            assert np.array_equal(fa[g][k][()], fb[g][k][()]), (g, k)
with h5py.File(a + '/checkpoint.h5') as fa, h5py.File(b + '/checkpoint.h5') as fb:
    same(fa, fb, ('arrays', 'scalars'))
    assert dict(fa['texts'].attrs) == dict(fb['texts'].attrs)
sa, sb = (sorted(glob.glob(f + '/snapshots/fnpt_*.h5')) for f in (a, b))
assert [os.path.basename(f) for f in sa] == [os.path.basename(f) for f in sb], (sa, sb)
for x, y in zip(sa, sb):
    with h5py.File(x) as fa, h5py.File(y) as fb:
        assert fa.attrs['time'] == fb.attrs['time'] and sorted(fa.keys()) == sorted(fb.keys())
        for k in fa:
            assert np.array_equal(fa[k][()], fb[k][()]), (y, k)
" "$a" "$b" || fail "$b: run.json, the checkpoint or the snapshots differ from the one-go run's"
}
split_run() { # name, launcher..., --, case, the split time, the runs' arguments
  local name="$1"; shift
  local launch=(); while [ "$1" != "--" ]; do launch+=("$1"); shift; done; shift
  local case_file="$1" split="$2"; shift 2
  "${launch[@]}" "$hyflume" run "$case_file" --out "$work/$name-one" "$@" > "$work/$name-one.log" 2>&1
  local rc_one=$?
  if [ -n "${OLDER_RUN:-}" ]; then
    # An older run without checkpoints in the folder, with more snapshots than the new one writes.
    "$hyflume" run "$case_file" --out "$work/$name" "$@" --set "Time/Checkpoint interval=0" \
      --set "Time/Snapshot interval=0.5" > "$work/$name-0.log" 2>&1 || fail "$name: the older run exited $?"
  fi
  "${launch[@]}" "$hyflume" run "$case_file" --out "$work/$name" "$@" --set "Time/End time=$split" > "$work/$name-1.log" 2>&1 \
    || fail "$name: the first part exited $?: $(tail -3 "$work/$name-1.log")"
  [ -f "$work/$name/checkpoint.h5" ] || fail "$name: no checkpoint.h5 after the first part"
  if [ -n "${KILLED_ROWS:-}" ]; then
    # What a run killed after its checkpoint leaves: rows and a field snapshot past it.
    for f in probes.csv steps.csv; do
      tail -n +"$(($(wc -l < "$work/$name/$f") + 1))" "$work/$name-one/$f" | head -3 >> "$work/$name/$f"
      tail -n +"$(($(wc -l < "$work/$name/$f") + 1))" "$work/$name-one/$f" | head -1 | head -c 7 >> "$work/$name/$f"
    done
    local n; n=$(ls "$work/$name/snapshots" | wc -l)
    cp "$work/$name-one/snapshots/fnpt_$(printf %06d "$n").h5" "$work/$name/snapshots/"
  fi
  "${launch[@]}" "$hyflume" run "$case_file" --out "$work/$name" "$@" --resume > "$work/$name-2.log" 2>&1
  local rc_two=$?
  [ $rc_one -eq $rc_two ] || fail "$name: the one-go run exited $rc_one, the resumed one $rc_two: $(tail -3 "$work/$name-2.log")"
  grep -q "resumed from" "$work/$name-2.log" || fail "$name: the log does not say it resumed"
  same_run "$work/$name-one" "$work/$name"
}

flume="$cases/fnpt_flume_regular.prm"
OLDER_RUN=1 KILLED_ROWS=1 split_run moving -- "$flume" 4.5 "${coarse[@]}" --set "Time/End time=8" --set "Time/Snapshot interval=2" \
  --set "Time/Checkpoint interval=1.5" --set "Wavemaker/Geometry=moving" --set "FNPT/Mesh/Refactorisation interval=3"
split_run abm4 -- "$flume" 4.5 "${coarse[@]}" --set "Time/End time=8" --set "Time/Snapshot interval=2" \
  --set "Time/Checkpoint interval=1.5" --set "FNPT/Time stepping/Integrator=abm4"
split_run breaking -- "$cases/fnpt_breaking.prm" 2.5 --set "FNPT/Mesh/Cells along x=100" \
  --set "FNPT/Time stepping/Time step=0.01" --set "Time/Checkpoint interval=0.5" --set "Time/Snapshot interval=0"
grep -q "warning: 2dx" "$work/breaking-1.log" || fail "breaking: the monitor warned nothing before the split"
! grep -q "warning" "$work/breaking-2.log" || fail "breaking: the resumed run warned again"
[ "$(/usr/bin/python3 -c "import json; print(json.load(open('$work/breaking/run.json'))['status'])")" = failed ] \
  || fail "breaking: the resumed run did not stop on the predicted breaking"
before=$(ls -d /tmp/hyflume-* 2> /dev/null | wc -l)
split_run mpi mpirun -np 2 -- "$flume" 4.5 "${coarse[@]}" --set "Time/End time=8" --set "Time/Snapshot interval=2" \
  --set "Time/Checkpoint interval=1.5" --set "FNPT/Mesh/Linear solver=amg" --set "FNPT/Mesh/Triangulation=distributed" \
  --set "FNPT/Mesh/Refactorisation interval=3"
[ "$(ls -d /tmp/hyflume-* 2> /dev/null | wc -l)" = "$before" ] || fail "mpi: a rank left its scratch folder"

# SIGTERM at some step: exit 143 and a checkpoint there; resumed, the run that was not stopped.
# (The run is long enough, about 3 s of wall time, that the signal comes well before its end.)
long=("${coarse[@]}" --set "Time/End time=80" --set "Time/Snapshot interval=0" --set "Time/Checkpoint interval=1000")
"$hyflume" run "$flume" --out "$work/long-one" "${long[@]}" > "$work/long-one.log" 2>&1 || fail "long run exited $?"
"$hyflume" run "$flume" --out "$work/long" "${long[@]}" > "$work/long-1.log" 2>&1 &
pid=$!
for _ in $(seq 100); do [ -s "$work/long/steps.csv" ] && break; sleep 0.05; done
sleep 0.3
kill -TERM $pid; wait $pid; rc=$?
[ $rc -eq 143 ] || fail "SIGTERM: exit $rc, expected 143"
[ -f "$work/long/checkpoint.h5" ] || fail "SIGTERM: no checkpoint at the stop"
"$hyflume" run "$flume" --out "$work/long" "${long[@]}" --resume > "$work/long-2.log" 2>&1 || fail "resume after SIGTERM exited $?"
cmp "$work/long-one/probes.csv" "$work/long/probes.csv" || fail "SIGTERM and resume: probes.csv differs from the run not stopped"
cmp "$work/long-one/steps.csv" "$work/long/steps.csv" || fail "SIGTERM and resume: steps.csv differs from the run not stopped"

# Refusals: exit code 2, the entry named, every file of the folder as it was.
folder_sums() { (cd "$work/abm4" && find . -type f | sort | xargs md5sum); }
folder_sums > "$work/sums.before"
refused() { # what the message must name, then the launcher and the arguments
  local name="$1"; shift
  local launch=(); while [ "$1" != "--" ]; do launch+=("$1"); shift; done; shift
  timeout 120 "${launch[@]}" "$hyflume" run "$flume" --out "$work/abm4" "${coarse[@]}" --set "Time/Snapshot interval=2" \
    --set "Time/Checkpoint interval=1.5" --set "FNPT/Time stepping/Integrator=abm4" "$@" --resume > "$work/refused.log" 2>&1
  local rc=$?
  [ $rc -eq 2 ] || fail "resume with $* exited $rc, expected 2: $(tail -3 "$work/refused.log")"
  grep -q "$name" "$work/refused.log" || fail "message does not name $name: $(cat "$work/refused.log")"
  folder_sums | diff "$work/sums.before" - > /dev/null || fail "a refused resume ($*) changed the folder"
}
refused "FNPT/Mesh/Cells along x" -- --set "Time/End time=10" --set "FNPT/Mesh/Cells along x=80"
refused "Time/End time" -- --set "Time/End time=6"
refused "FNPT/Mesh/Cells along x" mpirun -np 2 -- --set "Time/End time=10" --set "FNPT/Mesh/Cells along x=80" \
  --set "FNPT/Mesh/Linear solver=mumps"
mv "$work/abm4/steps.csv" "$work/steps.moved"
folder_sums > "$work/sums.before"
refused "steps.csv" -- --set "Time/End time=10"
mv "$work/steps.moved" "$work/abm4/steps.csv"
# A new run in a folder an SPH run (or an older FNPT run) had written to: their snapshots and
# indices go, so that neither ParaView nor the scripts show them as this run's.
mkdir -p "$work/reused/snapshots"
for f in snapshots/particles_000000.h5 snapshots/fnpt_000009.h5 particles.xdmf; do echo old > "$work/reused/$f"; done
echo '{}' > "$work/reused/run.json" # a run's folder
"$hyflume" run "$flume" --out "$work/reused" "${coarse[@]}" --set "Time/End time=1" --set "Time/Snapshot interval=0.5" \
  > "$work/reused.log" 2>&1 || fail "run in a reused folder exited $?"
[ ! -e "$work/reused/particles.xdmf" ] && [ ! -e "$work/reused/snapshots/particles_000000.h5" ] \
  && [ ! -e "$work/reused/snapshots/fnpt_000009.h5" ] || fail "a new run kept an earlier run's snapshots: $(ls -R "$work/reused")"
[ "$(ls "$work/reused/snapshots" | wc -l)" = 3 ] || fail "a new run in a reused folder: $(ls "$work/reused/snapshots")"
echo "ok"
