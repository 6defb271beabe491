#!/bin/bash
# usage: validation_scripts.sh SCRIPTS_DIR REPO_ROOT
# The validation scripts' options that run nothing long: --set on the default folders is refused
# with exit code 2 by validate_sph_motion.py and validate_dambreak.py (the committed reports would
# be overwritten, and finished runs of another setting reused); with folders of its own and
# --analyse-only, validate_sph_motion.py skips the runs that have not finished and writes no
# report; cost_accuracy.py --time-step --plot-only redraws the committed time-step figure from its
# JSON into another folder.
set -u
scripts="$1"; root="$2"
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
py=/usr/bin/python3
for s in validate_sph_motion.py validate_dambreak.py; do
  $py "$scripts/$s" --set "SPH/Time stepping/CFL=0.9" > "$work/out" 2> "$work/err"
  rc=$?
  [ $rc -eq 2 ] || fail "$s --set on the default folders: exit $rc, expected 2"
  grep -q -- "--set needs a --work" "$work/err" || fail "$s: no message naming --set and --work: $(cat "$work/err")"
done
$py "$scripts/validate_sph_motion.py" --analyse-only --only standing_wave --set "SPH/Time stepping/CFL=0.9" \
    --work "$work/runs" --reports "$work/reports" > "$work/out" 2>&1 || fail "analyse-only exited $?: $(cat "$work/out")"
grep -q "skipped: run standing_50 has not finished" "$work/out" || fail "analyse-only did not skip: $(cat "$work/out")"
[ ! -e "$work/reports/sph_standing_wave/README.md" ] || fail "a report was written without runs"
mkdir -p "$work/plot"
cp "$root/docs/validation/cost_accuracy/time_step_results.json" "$work/plot/"
$py "$scripts/cost_accuracy.py" --time-step --plot-only --out "$work/plot" --work "$work/nowork" > "$work/out" 2>&1 \
  || fail "cost_accuracy.py --time-step --plot-only exited $?: $(cat "$work/out")"
[ "$(stat -c %s "$work/plot/time_step.png" 2>/dev/null || echo 0)" -gt 20000 ] || fail "no time_step.png"
[ ! -e "$work/nowork" ] || fail "--plot-only created the work folder"
echo "validation scripts: ok"
