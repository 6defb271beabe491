#!/bin/bash
# ctest fnpt.mpi_two_ranks_reproduce_serial_gauges: the regular-wave flume (cases/fnpt_flume_regular.prm
# at coarse size, 8 s) run serially with CHOLMOD (the default) and on two MPI ranks with the PETSc solvers
# (MUMPS Cholesky; CG + BoomerAMG to 1e-12), each with the replicated mesh and with the
# parallel::distributed::Triangulation (FNPT/Mesh/Triangulation = distributed, each rank assembling
# its own cells): every gauge, pressure and velocity probe must agree with the serial run to 1e-8 of
# the largest elevation (issue 4), and the distributed runs must split the cells between the ranks.
# The ranks other than 0 must leave no output behind.
# usage: mpi_matches_serial.sh HYFLUME CASE
set -u
hyflume=$1; case_file=$2
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
sets=(--set "Time/End time=8" --set "Time/Snapshot interval=4" --set "FNPT/Mesh/Cells along x=60"
      --set "FNPT/Mesh/Cells along z=4")
"$hyflume" run "$case_file" --out "$out/serial" "${sets[@]}" > "$out/serial.log" 2>&1 || { echo "serial run failed"; tail -5 "$out/serial.log"; exit 1; }
for solver in mumps amg; do
  for tria in replicated distributed; do
    mpirun -np 2 "$hyflume" run "$case_file" --out "$out/$solver-$tria" "${sets[@]}" --set "FNPT/Mesh/Linear solver=$solver" \
      --set "FNPT/Mesh/Triangulation=$tria" > "$out/$solver-$tria.log" 2>&1 ||
      { echo "mpirun -np 2 ($solver, $tria mesh) failed"; tail -5 "$out/$solver-$tria.log"; exit 1; }
  done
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
for solver in ("mumps-replicated", "amg-replicated", "mumps-distributed", "amg-distributed"):
    h2, par = probes(solver)
    assert h2 == head and len(par) == len(ser), solver + ": different probes or rows"
    run = json.load(open(os.path.join(out, solver, "run.json")))
    ranks = run["mpi_ranks"]
    if ranks != 2:
        sys.exit(f"{solver}: run.json says {ranks} MPI ranks, expected 2")
    if solver.endswith("distributed"):
        owned, held, cells = run["mesh"]["owned_cells_per_rank"], run["mesh"]["held_cells_per_rank"], run["mesh"]["cells"]
        if len(owned) != 2 or sum(owned) != cells or max(held) >= cells:
            sys.exit(f"{solver}: cells per rank owned {owned}, held {held} of {cells}: the mesh is not distributed")
        print(f"{solver}: the ranks own {owned} and hold {held} of {cells} cells")
        # The field snapshots gathered to rank 0: every cell once, the same fields as serially.
        import h5py
        import numpy as np
        for k in (1, 2):
            name = f"snapshots/fnpt_{k:06d}.h5"
            with h5py.File(os.path.join(out, "serial", name)) as a, h5py.File(os.path.join(out, solver, name)) as b:
                if b["cells"].shape != a["cells"].shape:
                    sys.exit(f"{solver}: {name} has {b['cells'].shape[0]} cells, the serial run {a['cells'].shape[0]}")
                for f in ("phi", "pressure"):
                    ra = np.sort(np.asarray(a[f]).ravel()); rb = np.asarray(b[f]).ravel()
                    lo, hi = abs(rb.min() - ra.min()), abs(rb.max() - ra.max())
                    if max(lo, hi) > 1e-6 * np.abs(ra).max():
                        sys.exit(f"{solver}: {name} field {f} range differs from the serial one by {max(lo, hi):.2e}")
    worst = max(abs(a[i] - b[i]) / (scale if head[i] in ("x3h", "x12", "mf1", "mf2", "mf3", "zone_mid") else max(1e-300, max(abs(r[i]) for r in ser)))
                for a, b in zip(ser, par) for i in cols)
    print(f"{solver} mesh on 2 ranks: largest probe difference {worst:.2e} of the serial run's scale")
    if not worst < 1e-8:
        sys.exit(f"{solver}: probes differ by {worst:.3e} (criterion 1e-8)")
PY
rc=$?
left=$(ls -d /tmp/hyflume-*-rank* 2>/dev/null | wc -l)
[ "$left" -eq 0 ] || { echo "ranks > 0 left $left scratch folders in /tmp"; exit 1; }
exit $rc
