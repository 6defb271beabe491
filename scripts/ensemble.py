#!/usr/bin/python3
"""An ensemble of an SPH case: the same run N times with the sound speed changed by parts in 1e9,
and the spread of what each probe reads, for design loads of violent flows.

Why: after a violent impact, SPH runs whose inputs differ by far less than anything physical
follow different trajectories (docs/validation/dambreak, "Nine runs that differ by parts in
10^9"): one run's peak pressure is a draw from a spread. This script runs the draws and reports
the spread (docs/user-guide.md, "For a design load").

usage: /usr/bin/python3 scripts/ensemble.py CASE [--runs 8] [--out DIR] [--set ENTRY=VALUE]...
           [--threads N] [--columns P1,P2] [--from T0] [--to T1] [--hyflume build/app/hyflume]

CASE is a case file or the name of a bundled case. Run k (k = 0 .. runs-1) sets SPH/Sound speed
to c0 (1 + k 1e-9) if the case gives c0, else SPH/Sound speed factor to its value times
(1 + k 1e-9); k = 0 is the case itself. The runs go one after the other into DIR/run_K (default
DIR: runs/ensemble-<case name>); a run finished before (its run.json says ok) is reused when the
script is called again with the same case file (the same contents), the same --set entries and
the same draw (DIR/run_K/ensemble_stamp.json records them), and run afresh otherwise. For every
probe column (or those of --columns) it reports, per run and over the ensemble (median,
smallest, largest, and over how many runs: a dry gauge reads nan), the largest value, the
smallest value and the mean, all over [--from, --to] (default: the whole run). The columns and
the window are checked on the first run, before the others. It writes DIR/ensemble.json,
DIR/ensemble.csv (one row per run and column) and DIR/ensemble.png (the columns of every run over
time, at most six columns). Exit code 0 when every run ran through; 3 if some did not (a
numerical failure, an interrupt: their status is in the JSON, the others are summarised) or none
did; 2 for bad arguments or a case hyflume refuses.
"""
import argparse
import hashlib
import json
import os
import subprocess
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from refdata import fail, probe_columns, read_csv, writable_folder  # noqa: E402

ROOT = os.path.dirname(HERE)
GLOBAL_COLUMNS = {"mass", "kinetic_energy", "potential_energy", "internal_energy", "damping_loss", "max_speed"}


def resolved(hyflume, case, sets):
    """The resolved parameters of the case with the --set entries (hyflume check), as entry -> text."""
    cmd = [hyflume, "check", case] + sum([["--set", s] for s in sets], [])
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        fail((r.stderr or r.stdout).strip().splitlines()[-1])
    values = {}
    for line in r.stdout.splitlines():
        if " = " in line and not line.startswith(" "):
            entry, _, rest = line.partition(" = ")
            values[entry.strip()] = rest.split("   (default")[0].strip()
    return values


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("case")
    ap.add_argument("--runs", type=int, default=8)
    ap.add_argument("--out", default=None)
    ap.add_argument("--set", action="append", default=[], metavar="ENTRY=VALUE")
    ap.add_argument("--threads", type=int, default=0, help="threads per run (default: all cores)")
    ap.add_argument("--columns", default="", help="probe columns to summarise, comma-separated (default: all probes)")
    ap.add_argument("--from", dest="t0", type=float, default=None, help="start of the window of every figure [s]")
    ap.add_argument("--to", dest="t1", type=float, default=None, help="end of the window of every figure [s]")
    ap.add_argument("--hyflume", default=os.path.join(ROOT, "build", "app", "hyflume"))
    a = ap.parse_args()
    if a.runs < 1:
        fail("--runs must be at least 1")
    if a.threads < 0:
        fail("--threads must be positive (0: all cores)")
    if a.t0 is not None and a.t1 is not None and not a.t1 > a.t0:
        fail(f"--to ({a.t1}) must be after --from ({a.t0})")
    if not os.access(a.hyflume, os.X_OK):
        fail(f"no hyflume program at '{a.hyflume}' (build it, or give --hyflume)")
    for s in a.set:
        if "=" not in s:
            fail(f"--set '{s}': expected ENTRY=VALUE")
        if s.split("=", 1)[0].strip() in ("SPH/Sound speed", "SPH/Sound speed factor"):
            fail(f"--set '{s}': the ensemble sets the sound speed itself")

    values = resolved(a.hyflume, a.case, a.set)
    if values.get("Case/Solver") != "sph":
        fail(f"case '{a.case}' is solved by {values.get('Case/Solver')}: an ensemble is for SPH runs "
             "(the FNPT tank is deterministic to round-off)")
    c0 = float(values["SPH/Sound speed"])
    entry, base = ("SPH/Sound speed", c0) if c0 > 0 else ("SPH/Sound speed factor", float(values["SPH/Sound speed factor"]))
    out = writable_folder(a.out or os.path.join("runs", "ensemble-" + values.get("Case/Name", "case")))

    # The stamp of a draw: the case file's contents (a bundled case's file, found as hyflume finds
    # it) and the program's version, so that a run is reused only for the same case and program.
    name = a.case[:-4] if a.case.endswith(".prm") else a.case
    bundled = os.path.join(os.environ.get("HYFLUME_CASES_DIR", os.path.join(ROOT, "cases")), name + ".prm")
    case_file = os.path.abspath(a.case if os.path.isfile(a.case) else bundled)
    digest = hashlib.sha256(open(case_file, "rb").read()).hexdigest() if os.path.isfile(case_file) else a.case
    version = subprocess.run([a.hyflume, "--version"], capture_output=True, text=True).stdout.strip()
    names = [c.strip() for c in a.columns.split(",") if c.strip()]
    # The columns the case's probes make, checked before the first run, not after it.
    columns = set(probe_columns({k[len("Probes/"):]: v for k, v in values.items() if k.startswith("Probes/")}))
    unknown = [c for c in names if c not in columns | GLOBAL_COLUMNS]
    if unknown:
        fail(f"--columns {', '.join(unknown)}: the case writes no such column; allowed: "
             f"{', '.join(sorted(columns) + sorted(GLOBAL_COLUMNS))}")

    def check_columns(d):
        """The columns and the window against the first run's probes.csv (before the other runs)."""
        probe_columns = [c for c in d if c != "t" and c not in GLOBAL_COLUMNS and not c.endswith("_wet")]
        missing = [c for c in names if c not in d]
        if missing:
            fail(f"probes.csv has no column {', '.join(missing)} (it has {', '.join(c for c in d if c != 't')})")
        if not names and not probe_columns:
            fail("the case has no probes (Probes/Pressure, Gauges, ...): nothing to summarise; give --columns, "
                 "e.g. kinetic_energy")
        t = d["t"]
        inside = np.ones_like(t, dtype=bool)
        if a.t0 is not None:
            inside &= t >= a.t0
        if a.t1 is not None:
            inside &= t <= a.t1
        if not inside.any():
            fail(f"no probe rows between {a.t0 if a.t0 is not None else t[0]:g} and "
                 f"{a.t1 if a.t1 is not None else t[-1]:g} s (the runs' probes span {t[0]:g} to {t[-1]:.6g} s)")
        return names or probe_columns

    runs, data = [], {}
    for k in range(a.runs):
        run_dir = os.path.join(out, f"run_{k}")
        value = f"{base * (1 + k * 1e-9):.15g}"
        stamp = {"case": case_file, "case_sha256": digest, "version": version, "sets": a.set, "entry": entry,
                 "value": value}
        stamp_path = os.path.join(run_dir, "ensemble_stamp.json")
        info = None
        try:
            with open(stamp_path) as f:
                same_draw = json.load(f) == stamp
            with open(os.path.join(run_dir, "run.json")) as f:
                info = json.load(f)
            if not same_draw or info.get("status") != "ok" or not os.path.isfile(os.path.join(run_dir, "probes.csv")):
                info = None
        except (OSError, ValueError):
            info = None
        if info is None:
            cmd = [a.hyflume, "run", a.case, "--out", run_dir, "--set", f"{entry}={value}"]
            cmd += sum([["--set", s] for s in a.set], [])
            if a.threads > 0:
                cmd += ["--threads", str(a.threads)]
            if os.path.exists(os.path.join(run_dir, "checkpoint.h5")):
                os.remove(os.path.join(run_dir, "checkpoint.h5"))  # a new run of this draw
            if os.path.exists(stamp_path):
                os.remove(stamp_path)
            print(f"run {k + 1} of {a.runs}: {entry} = {value}", flush=True)
            r = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
            if r.returncode == 2:
                fail(f"hyflume refused the case (exit 2): {r.stderr.strip()}")
            try:
                with open(os.path.join(run_dir, "run.json")) as f:
                    info = json.load(f)
            except (OSError, ValueError):
                info = {"status": f"no run.json (hyflume exited {r.returncode})", "message": r.stderr.strip()[-300:]}
            os.makedirs(run_dir, exist_ok=True)
            with open(stamp_path, "w") as f:
                json.dump(stamp, f)
        runs.append({"k": k, "dir": run_dir, entry: float(value), "status": info.get("status"),
                     "message": info.get("message", "")})
        if info.get("status") == "ok":
            data[k] = read_csv(os.path.join(run_dir, "probes.csv"))
            if len(data) == 1:
                names = check_columns(data[k])

    ok = [r for r in runs if r["status"] == "ok"]
    if not ok:
        fail("no run of the ensemble ran through: " + "; ".join(f"{r['status']}: {r['message']}" for r in runs), 3)

    summary = {"case": a.case, "perturbed_entry": entry, "base_value": base, "sets": a.set,
               "window": [a.t0, a.t1], "runs": runs, "columns": {}}
    rows = []
    for name in names:
        per_run = []
        for r in ok:
            d = data[r["k"]]
            t, v = d["t"], d[name]
            w = np.ones_like(t, dtype=bool)
            if a.t0 is not None:
                w &= t >= a.t0
            if a.t1 is not None:
                w &= t <= a.t1
            finite = w & np.isfinite(v)
            if not finite.any():
                continue
            i_max = np.nanargmax(np.where(finite, v, -np.inf))
            i_min = np.nanargmin(np.where(finite, v, np.inf))
            per_run.append({"k": r["k"], "max": float(v[i_max]), "t_max": float(t[i_max]), "min": float(v[i_min]),
                            "t_min": float(t[i_min]), "mean": float(np.mean(v[finite]))})
            rows.append([r["k"], name, v[i_max], t[i_max], v[i_min], t[i_min], np.mean(v[finite])])
        stats = {}
        for key in ("max", "min", "mean"):
            x = np.array([p[key] for p in per_run])
            if x.size:
                stats[key] = {"median": float(np.median(x)), "smallest": float(x.min()), "largest": float(x.max()),
                              "runs": int(x.size)}
        summary["columns"][name] = {"runs": per_run, "ensemble": stats}

    with open(os.path.join(out, "ensemble.json"), "w") as f:
        json.dump(summary, f, indent=1)
    with open(os.path.join(out, "ensemble.csv"), "w") as f:
        f.write("run,column,max,t_max,min,t_min,mean\n")
        for r in rows:
            f.write(",".join(str(x) if isinstance(x, str) else f"{x:.10g}" for x in r) + "\n")

    window = (f"{a.t0 if a.t0 is not None else 0:g} s to " + (f"{a.t1:g} s" if a.t1 is not None else "the end of the runs"))
    print(f"{len(ok)} of {len(runs)} runs ran through ({entry} = {base:.10g} x (1 + k 1e-9)); window {window}")
    print(f"{'column':>16} {'largest: median':>16} {'[smallest, largest]':>28} {'mean: median':>14} {'[smallest, largest]':>28}  runs")
    for name in names:
        e = summary["columns"][name]["ensemble"]
        if not e:
            print(f"{name:>16} {'no value in the window (nan: dry) in any run':>60}")
            continue
        print(f"{name:>16} {e['max']['median']:16.6g} [{e['max']['smallest']:12.6g}, {e['max']['largest']:12.6g}] "
              f"{e['mean']['median']:14.6g} [{e['mean']['smallest']:12.6g}, {e['mean']['largest']:12.6g}]  {e['max']['runs']}")

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    shown = names[:6]
    fig, axes = plt.subplots(len(shown), 1, figsize=(9, 2.4 * len(shown)), sharex=True, squeeze=False,
                             constrained_layout=True)
    for ax, name in zip(axes[:, 0], shown):
        for r in ok:
            d = data[r["k"]]
            ax.plot(d["t"], d[name], lw=0.7, alpha=0.7, label=f"k = {r['k']}")
        ax.set_ylabel(name)
        ax.grid(alpha=0.3)
    axes[-1, 0].set_xlabel("t [s]")
    axes[0, 0].set_title(f"{len(ok)} runs, {entry} x (1 + k 1e-9)")
    if len(ok) <= 10:
        axes[0, 0].legend(fontsize=7, ncol=5)
    fig.savefig(os.path.join(out, "ensemble.png"), dpi=110)
    print(f"wrote {os.path.join(out, 'ensemble.json')}, ensemble.csv, ensemble.png")
    return 0 if len(ok) == len(runs) else 3


if __name__ == "__main__":
    sys.exit(main())
