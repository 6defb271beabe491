#!/bin/bash
# usage: ensemble.sh HYFLUME SCRIPTS_DIR CASES_DIR
# scripts/ensemble.py on the tiny dam break: two runs, the second with the sound speed factor
# changed by one part in 1e9 (as run.json records), the summary of the asked columns over both
# (ensemble.json, ensemble.csv, ensemble.png); run again, the finished runs are reused; an FNPT
# case and a window without rows are refused with exit code 2.
set -u
hyflume="$1"; scripts="$2"; cases="$3"
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
ens() { /usr/bin/python3 "$scripts/ensemble.py" "$@" --hyflume "$hyflume" --threads 1; }
ens "$cases/tiny_dambreak.prm" --runs 2 --out "$work/e" --columns P1,front > "$work/log" 2>&1 || fail "exit $?: $(cat "$work/log")"
/usr/bin/python3 - "$work/e" <<'PY' || fail "the ensemble's outputs"
import json, os, sys
e = sys.argv[1]
s = json.load(open(os.path.join(e, "ensemble.json")))
assert [r["status"] for r in s["runs"]] == ["ok", "ok"], s["runs"]
assert s["perturbed_entry"] == "SPH/Sound speed factor"
factors = [float(json.load(open(os.path.join(e, f"run_{k}", "run.json")))["parameters"]["SPH"]["Sound speed factor"]) for k in (0, 1)]
assert factors[0] == 10 and abs(factors[1] / factors[0] - 1 - 1e-9) < 1e-12, factors
assert sorted(s["columns"]) == ["P1", "front"]
for c in s["columns"].values():
    assert len(c["runs"]) == 2 and c["ensemble"]["max"]["smallest"] <= c["ensemble"]["max"]["median"] <= c["ensemble"]["max"]["largest"]
assert s["columns"]["front"]["ensemble"]["max"]["median"] > 0.3  # the front ran out from the 0.3 m column
rows = open(os.path.join(e, "ensemble.csv")).read().splitlines()
assert rows[0] == "run,column,max,t_max,min,t_min,mean" and len(rows) == 5, rows
assert os.path.getsize(os.path.join(e, "ensemble.png")) > 1000
PY
ens "$cases/tiny_dambreak.prm" --runs 2 --out "$work/e" --columns P1,front > "$work/log2" 2>&1 || fail "second call exited $?"
! grep -q "^run 1 of" "$work/log2" || fail "the finished runs were not reused"
ens fnpt_flume_regular --runs 2 --out "$work/f" > "$work/log3" 2>&1; rc=$?
[ $rc -eq 2 ] && grep -q "an ensemble is for SPH runs" "$work/log3" || fail "an FNPT case: exit $rc, $(cat "$work/log3")"
ens "$cases/tiny_dambreak.prm" --runs 2 --out "$work/e" --from 5 > "$work/log4" 2>&1; rc=$?
[ $rc -eq 2 ] && grep -q "no probe rows" "$work/log4" || fail "an empty window: exit $rc, $(cat "$work/log4")"
# A column the case does not write is refused before any run.
ens "$cases/tiny_dambreak.prm" --runs 2 --out "$work/g" --columns P1,P9 > "$work/log5" 2>&1; rc=$?
[ $rc -eq 2 ] && grep -q "the case writes no such column" "$work/log5" && [ ! -e "$work/g/run_0" ] \
  || fail "an unknown column: exit $rc, $(cat "$work/log5")"
echo "ok"
