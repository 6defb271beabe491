#!/bin/bash
# ctest fnpt.mpi_two_ranks_reproduce_serial_gauges: the regular-wave flume (cases/fnpt_flume_regular.prm
# at coarse size, 8 s) run serially with CHOLMOD (the default) and on two MPI ranks with the PETSc solvers
# (MUMPS Cholesky; CG + BoomerAMG to 1e-12): every gauge, pressure and velocity probe must agree
# with the serial run to 1e-8 of the largest elevation (issue 4). The ranks other than 0 must leave
# no output behind.
# usage: mpi_matches_serial.sh HYFLUME CASE
set -u
hyflume=$1; case_file=$2
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
sets=(--set "Time/End time=8" --set "Time/Snapshot interval=0" --set "FNPT/Mesh/Cells along x=60"
      --set "FNPT/Mesh/Cells along z=4")
"$hyflume" run "$case_file" --out "$out/serial" "${sets[@]}" > "$out/serial.log" 2>&1 || { echo "serial run failed"; tail -5 "$out/serial.log"; exit 1; }
for solver in mumps amg; do
  mpirun -np 2 "$hyflume" run "$case_file" --out "$out/$solver" "${sets[@]}" --set "FNPT/Mesh/Linear solver=$solver" \
    > "$out/$solver.log" 2>&1 || { echo "mpirun -np 2 ($solver) failed"; tail -5 "$out/$solver.log"; exit 1; }
done
/usr/bin/python3 - "$out" <<'PY'
import csv, json, os, sys
out = sys.argv[1]
def probes(run):
    rows = list(csv.reader(open(os.path.join(out, run, "probes.csv"))))
    return rows[0], [[float(v) for v in r] for r in rows[1:]]
head, ser = probes("serial")
cols = [i for i, h in enumerate(head) if h != "t" and not h.startswith(("volume", "kinetic", "potential", "paddle"))]
scale = max(abs(r[i]) for r in ser for i in cols if head[i] in ("x3h", "x12", "mf1", "mf2", "mf3", "zone_mid"))
for solver in ("mumps", "amg"):
    h2, par = probes(solver)
    assert h2 == head and len(par) == len(ser), solver + ": different probes or rows"
    ranks = json.load(open(os.path.join(out, solver, "run.json")))["mpi_ranks"]
    if ranks != 2:
        sys.exit(f"{solver}: run.json says {ranks} MPI ranks, expected 2")
    worst = max(abs(a[i] - b[i]) / (scale if head[i] in ("x3h", "x12", "mf1", "mf2", "mf3", "zone_mid") else max(1e-300, max(abs(r[i]) for r in ser)))
                for a, b in zip(ser, par) for i in cols)
    print(f"{solver} on 2 ranks: largest probe difference {worst:.2e} of the serial run's scale")
    if not worst < 1e-8:
        sys.exit(f"{solver}: probes differ by {worst:.3e} (criterion 1e-8)")
PY
rc=$?
left=$(ls -d /tmp/hyflume-*-rank* 2>/dev/null | wc -l)
[ "$left" -eq 0 ] || { echo "ranks > 0 left $left scratch folders in /tmp"; exit 1; }
exit $rc
