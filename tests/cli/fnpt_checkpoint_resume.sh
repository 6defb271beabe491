#!/bin/bash
# usage: fnpt_checkpoint_resume.sh HYFLUME CASES_DIR
# Checkpoints and --resume of FNPT runs (Time/Checkpoint interval): each set-up is run in one go
# and in two parts, the second resumed from the first's checkpoint, and probes.csv and steps.csv
# must be byte for byte the same, as must the run's sums in run.json (monitor, conservation,
# steps):
#  - the piston flume (cases/fnpt_flume_regular.prm, coarse) with the paddle on its moving
#    position and the factorisation kept for 3 stages, after rows and a field snapshot of a run
#    killed past its checkpoint were added to its folder (the same snapshot times after);
#  - the same with the ABM4 integrator (its history of rates);
#  - the solitary wave on the slope (cases/fnpt_breaking.prm), split after the monitor's first
#    warning and before the predicted breaking that stops it (exit 3 either way, the same breaking);
#  - two MPI ranks, distributed mesh, CG + AMG warm-started (the ranks leave no scratch folder);
#  - a run stopped by SIGTERM (exit 143, a checkpoint at the stop) and resumed: with the default
#    direct solver a checkpoint changes nothing, so it matches the run that was not stopped.
# Then the refusals: another mesh, an end time not after the checkpoint (exit 2, the entry named).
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
import json, sys
a, b = (json.load(open(f + '/run.json')) for f in sys.argv[1:])
for key in ('monitor', 'conservation', 'steps', 'status', 'breaking', 'snapshots', 'simulated_time'):
    assert a[key] == b[key], (key, a[key], b[key])
assert 'resumed_from' in b and 'resumed_from' not in a
" "$a" "$b" || fail "$b: run.json differs from the one-go run's"
}
split_run() { # name, launcher..., --, case, the split time, the runs' arguments
  local name="$1"; shift
  local launch=(); while [ "$1" != "--" ]; do launch+=("$1"); shift; done; shift
  local case_file="$1" split="$2"; shift 2
  "${launch[@]}" "$hyflume" run "$case_file" --out "$work/$name-one" "$@" > "$work/$name-one.log" 2>&1
  local rc_one=$?
  "${launch[@]}" "$hyflume" run "$case_file" --out "$work/$name" "$@" --set "Time/End time=$split" > "$work/$name-1.log" 2>&1 \
    || fail "$name: the first part exited $?: $(tail -3 "$work/$name-1.log")"
  [ -f "$work/$name/checkpoint.h5" ] || fail "$name: no checkpoint.h5 after the first part"
  if [ -n "${KILLED_ROWS:-}" ]; then
    # What a run killed after its checkpoint leaves: rows and a field snapshot past it.
    for f in probes.csv steps.csv; do
      tail -n +"$(($(wc -l < "$work/$name/$f") + 1))" "$work/$name-one/$f" | head -3 >> "$work/$name/$f"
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
KILLED_ROWS=1 split_run moving -- "$flume" 4.5 "${coarse[@]}" --set "Time/End time=8" --set "Time/Snapshot interval=2" \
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
long=("${coarse[@]}" --set "Time/End time=50" --set "Time/Snapshot interval=0" --set "Time/Checkpoint interval=1000")
"$hyflume" run "$flume" --out "$work/long-one" "${long[@]}" > "$work/long-one.log" 2>&1 || fail "long run exited $?"
"$hyflume" run "$flume" --out "$work/long" "${long[@]}" > "$work/long-1.log" 2>&1 &
pid=$!
for _ in $(seq 100); do [ -s "$work/long/steps.csv" ] && break; sleep 0.05; done
sleep 0.5
kill -TERM $pid; wait $pid; rc=$?
[ $rc -eq 143 ] || fail "SIGTERM: exit $rc, expected 143"
[ -f "$work/long/checkpoint.h5" ] || fail "SIGTERM: no checkpoint at the stop"
"$hyflume" run "$flume" --out "$work/long" "${long[@]}" --resume > "$work/long-2.log" 2>&1 || fail "resume after SIGTERM exited $?"
cmp "$work/long-one/probes.csv" "$work/long/probes.csv" || fail "SIGTERM and resume: probes.csv differs from the run not stopped"
cmp "$work/long-one/steps.csv" "$work/long/steps.csv" || fail "SIGTERM and resume: steps.csv differs from the run not stopped"

# Refusals: exit code 2, the entry named, probes.csv as it was.
cp "$work/abm4/probes.csv" "$work/probes.before"
refused() { # what the message must name, then the arguments
  local name="$1"; shift
  "$hyflume" run "$flume" --out "$work/abm4" "${coarse[@]}" --set "Time/Checkpoint interval=1.5" \
    --set "FNPT/Time stepping/Integrator=abm4" "$@" --resume > "$work/refused.log" 2>&1
  local rc=$?
  [ $rc -eq 2 ] || fail "resume with $* exited $rc, expected 2"
  grep -q "$name" "$work/refused.log" || fail "message does not name $name: $(cat "$work/refused.log")"
}
refused "FNPT/Mesh/Cells along x" --set "Time/End time=10" --set "FNPT/Mesh/Cells along x=80"
refused "Time/End time" --set "Time/End time=6"
cmp "$work/probes.before" "$work/abm4/probes.csv" || fail "a refused resume changed probes.csv"
echo "ok"
