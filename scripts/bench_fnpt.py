#!/usr/bin/python3
"""Benchmark of the FNPT far field (issue 4, section 3): cost per simulated wave period of the
regular-wave flume (cases/fnpt_flume_regular.prm: d = 1 m, omega = 3.13 rad/s, T = 2.007 s,
wavelength 5.24 m) made 10, 20, 50 and 100 wavelengths long (plus a two-wavelength damping zone),
Q2 with 16 surface nodes per wavelength and 4 sigma layers, RK4 at T/50, on --threads threads
(default 1; the stiffness assembly and deal.II's vector operations use them).

For each length it runs --periods periods (default 5) and reports, from run.json (the solver's own
timers): wall seconds per simulated period, split into assembly (matrix and Neumann load),
factorisation (or AMG set-up; once per RK stage at interval 1), solves (back-substitutions, CG) and
the rest (surface operators, monitor, probes, output); the dofs; and the fitted exponent of cost
against length. Each length runs with the FNPT/Mesh/Refactorisation intervals of --intervals (1: a
factorisation at every RK stage; N: every N-th stage, CG preconditioned by it in between) and the
FNPT/Mesh/Linear solver of --solver (cholmod, umfpack, mumps, amg; mumps and amg on --ranks MPI
ranks) and the FNPT/Mesh/Triangulation of --triangulation (replicated, or distributed: a
parallel::distributed::Triangulation, each rank assembling its own cells; mumps or amg).
Real-time target (issue 4): the 100-wavelength flume at least as fast as real time, i.e.
wall seconds per period <= T.
--checkpoint-periods P writes a checkpoint (Time/Checkpoint interval) every P periods (0: none),
to measure what checkpoints cost.
Timing is only meaningful on a quiet machine: the script records the load average before and
after each run and refuses to start above --max-load unless --force.

usage: /usr/bin/python3 scripts/bench_fnpt.py [--hyflume build/app/hyflume] [--lengths 10,20,50,100] [--intervals 1,8]
       [--periods 5] [--steps-per-period 50] [--threads 1] [--solver umfpack|mumps|amg] [--ranks 1]
       [--triangulation replicated|distributed] [--checkpoint-periods P]
       [--out runs/bench_fnpt/bench.json] [--force]
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
from refdata import positive_int_list, run_hyflume  # noqa: E402
CASE = os.path.join(ROOT, "cases", "fnpt_flume_regular.prm")
G, D, OMEGA = 9.81, 1.0, 3.13
T = 2 * math.pi / OMEGA


def wavenumber(omega, d):
    k = omega * omega / G
    for _ in range(100):
        k -= (G * k * math.tanh(k * d) - omega * omega) / (G * math.tanh(k * d) + G * k * d / math.cosh(k * d) ** 2)
    return k


LAMBDA = 2 * math.pi / wavenumber(OMEGA, D)


def run(hyflume, out, n_lambda, periods, ppw, nz, interval, steps_per_period=50, threads=1, solver="cholmod", ranks=1,
        integrator="rk4", filter_interval=0, triangulation="replicated", checkpoint_periods=0):
    length = (n_lambda + 2) * LAMBDA
    cells = int(round((n_lambda + 2) * ppw / 2))  # Q2: two surface nodes per cell
    sets = [f"Geometry/Length={length}", f"FNPT/Mesh/Cells along x={cells}", f"FNPT/Mesh/Cells along z={nz}",
            f"Absorption/Damping zone/Length={2 * LAMBDA}", f"Time/End time={periods * T}",
            "Time/Snapshot interval=0", "Time/Probe interval=0.02", f"FNPT/Time stepping/Steps per period={steps_per_period}",
            "Probes/Gauges=x3h: 3; x12: 12", "Probes/Pressure=", "Probes/Velocity=", "Case/Name=bench_fnpt",
            f"FNPT/Mesh/Refactorisation interval={interval}", f"FNPT/Mesh/Linear solver={solver}",
            f"FNPT/Time stepping/Integrator={integrator}", f"FNPT/Time stepping/Filter interval={filter_interval}",
            f"FNPT/Mesh/Triangulation={triangulation}", f"Time/Checkpoint interval={checkpoint_periods * T}"]
    cmd = [hyflume, "run", CASE, "--out", out, "--threads", str(threads)] + sum([["--set", s] for s in sets], [])
    if ranks > 1:
        cmd = ["mpirun", "--allow-run-as-root", "-np", str(ranks)] + cmd
    load0 = os.getloadavg()[0]
    run_hyflume(cmd, check=True, stdout=subprocess.DEVNULL, env=dict(os.environ, OMP_NUM_THREADS="1"))
    load1 = os.getloadavg()[0]
    with open(os.path.join(out, "run.json")) as f:
        js = json.load(f)
    sim = js["simulated_time"]
    per = lambda s: s / sim * T  # seconds per simulated period
    tm = js["timings"]
    rest = js["wall_seconds"] - tm["assembly"] - tm["factorization"] - tm["solve"]
    return {"wavelengths": n_lambda, "threads": threads, "solver": solver, "mpi_ranks": ranks, "integrator": integrator,
            "triangulation": triangulation,
            "filter_interval": filter_interval, "checkpoint_periods": checkpoint_periods,
            "refactorisation_interval": interval, "steps_per_period": steps_per_period,
            "cg_iterations_per_solve": tm.get("cg_iterations", 0) / max(1, tm.get("cg_solves", 0)), "length_m": length, "cells_x": cells, "cells_z": nz, "dofs": js["dofs"],
            "steps": js["steps"], "wall_seconds": js["wall_seconds"],
            "seconds_per_period": per(js["wall_seconds"]), "assembly_per_period": per(tm["assembly"]),
            "factorization_per_period": per(tm["factorization"]), "solve_per_period": per(tm["solve"]),
            "rest_per_period": per(rest), "factorizations": tm["factorizations"],
            "ms_per_factorization": 1e3 * tm["factorization"] / max(1, tm["factorizations"]),
            "real_time_factor": per(js["wall_seconds"]) / T, "load_before": load0, "load_after": load1}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--hyflume", default=os.path.join(ROOT, "build", "app", "hyflume"))
    ap.add_argument("--lengths", default="10,20,50,100", type=positive_int_list)
    ap.add_argument("--periods", type=float, default=5)
    ap.add_argument("--ppw", type=float, default=16)
    ap.add_argument("--nz", type=int, default=4)
    ap.add_argument("--steps-per-period", type=float, default=50,
                    help="RK4 steps per period (relative phase error (omega dt)^4/120, amplitude loss (omega dt)^6/144 per step)")
    ap.add_argument("--intervals", default="1,8", type=positive_int_list,
                    help="FNPT/Mesh/Refactorisation interval values: 1 factorises every RK stage; N > 1 uses CG "
                         "preconditioned by the last factorisation in between")
    ap.add_argument("--out", default=os.path.join(ROOT, "runs", "bench_fnpt", "bench.json"))
    ap.add_argument("--max-load", type=float, default=0.6)
    ap.add_argument("--threads", type=int, default=1, help="threads per process (assembly, vector operations)")
    ap.add_argument("--solver", default="cholmod", choices=["cholmod", "umfpack", "mumps", "amg"], help="FNPT/Mesh/Linear solver")
    ap.add_argument("--ranks", type=int, default=1, help="MPI ranks (mpirun -np; mumps or amg)")
    ap.add_argument("--triangulation", default="replicated", choices=["replicated", "distributed"],
                    help="FNPT/Mesh/Triangulation (distributed: mumps or amg)")
    ap.add_argument("--integrator", default="rk4", choices=["rk4", "abm4"], help="FNPT/Time stepping/Integrator")
    ap.add_argument("--filter-interval", type=int, default=0, help="FNPT/Time stepping/Filter interval")
    ap.add_argument("--checkpoint-periods", type=float, default=0, help="a checkpoint every this many periods (0: none)")
    ap.add_argument("--force", action="store_true")
    a = ap.parse_args()
    load = os.getloadavg()[0]
    if load > a.max_load and not a.force:
        raise SystemExit(f"load average {load:.2f}: something else is running; refusing to time (--force)")
    res = {"machine": os.uname().nodename, "cpus": os.cpu_count(), "period": T, "wavelength": LAMBDA,
           "surface_nodes_per_wavelength": a.ppw, "cells_z": a.nz, "steps_per_period": a.steps_per_period, "threads": a.threads, "solver": a.solver, "mpi_ranks": a.ranks, "integrator": a.integrator,
           "triangulation": a.triangulation, "checkpoint_periods": a.checkpoint_periods, "load_at_start": load, "runs": []}
    with tempfile.TemporaryDirectory() as tmp:
        for interval in a.intervals:
            for n in a.lengths:
                r = run(a.hyflume, os.path.join(tmp, f"l{n}_i{interval}"), n, a.periods, a.ppw, a.nz, interval,
                        a.steps_per_period, a.threads, a.solver, a.ranks, a.integrator, a.filter_interval,
                        a.triangulation, a.checkpoint_periods)
                print(json.dumps(r))
                res["runs"].append(r)
    runs = res["runs"]
    import numpy as np
    for interval in sorted({r["refactorisation_interval"] for r in runs}):
        rs = [r for r in runs if r["refactorisation_interval"] == interval]
        if len(rs) < 2:
            continue
        L = np.log([r["dofs"] for r in rs])
        for key in ("seconds_per_period", "factorization_per_period", "assembly_per_period"):
            res[f"exponent_{key}_vs_dofs_interval_{interval}"] = float(np.polyfit(L, np.log([r[key] for r in rs]), 1)[0])
    os.makedirs(os.path.dirname(a.out), exist_ok=True)
    with open(a.out, "w") as f:
        json.dump(res, f, indent=2)
    print("| wavelengths | refact. interval | length [m] | cells | dofs | s/period | assembly | factorisation | solves (CG its) | rest | x real time | load |")
    for r in runs:
        print(f"| {r['wavelengths']} | {r['refactorisation_interval']} | {r['length_m']:.0f} | {r['cells_x']} x {r['cells_z']} | {r['dofs']} | {r['seconds_per_period']:.2f} | "
              f"{r['assembly_per_period']:.2f} | {r['factorization_per_period']:.2f} | {r['solve_per_period']:.2f} ({r['cg_iterations_per_solve']:.1f}) | "
              f"{r['rest_per_period']:.2f} | {r['real_time_factor']:.2f} | {r['load_before']:.1f}-{r['load_after']:.1f} |")
    for k, v in res.items():
        if k.startswith("exponent"):
            print(k, f"{v:.2f}")


if __name__ == "__main__":
    sys.exit(main())
