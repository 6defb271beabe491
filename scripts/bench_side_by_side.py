#!/usr/bin/python3
"""Side-by-side timing of two hyflume binaries on the same run, the binaries in turn.

usage: bench_side_by_side.py BIN_A BIN_B [--rounds 3] [--spacing 0.005] [--end 1.0]
                             [--case cases/dambreak_zhou.prm] [--threads 2] [--json FILE]
                             [--set-a ENTRY=VALUE]... [--set-b ENTRY=VALUE]...

Runs the case (default: the Zhou dam break at H/dp = 120 for 1 s, no snapshots) ROUNDS times with
each binary, A then B in odd rounds and B then A in even ones, prints per run the wall seconds,
the particle force evaluations per second and the time shares of run.json, and says whether the
two binaries wrote the same probes.csv (--json: every run's run.json in one file). The VM's speed
drifts by more than most code changes gain, so compare the two binaries within a round, not
across tables measured at other times (docs/performance.md). Run it on an idle machine.
--set-a / --set-b add case entries to A's or B's runs only: with the same binary twice they
compare two settings (e.g. --set-b "SPH/Shifting strength=0.25").
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
from refdata import run_hyflume  # noqa: E402


def one_run(binary, a, out, extra):
    cmd = [binary, "run", os.path.abspath(a.case), "--out", out, "--threads", str(a.threads),
           "--set", f"SPH/Particle spacing={a.spacing}", "--set", f"Time/End time={a.end}",
           "--set", "Time/Snapshot interval=0"]
    for entry in extra:
        cmd += ["--set", entry]
    env = dict(os.environ, OMP_NUM_THREADS=str(a.threads))
    run_hyflume(cmd, cwd=ROOT, env=env, check=True, stdout=subprocess.DEVNULL)
    with open(os.path.join(out, "run.json")) as f:
        return json.load(f)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("bin_a")
    ap.add_argument("bin_b")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--spacing", type=float, default=0.005)
    ap.add_argument("--end", type=float, default=1.0)
    ap.add_argument("--case", default="cases/dambreak_zhou.prm")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--json", default="", help="write every run's run.json into this file")
    ap.add_argument("--set-a", action="append", default=[], help="case entry for A's runs only")
    ap.add_argument("--set-b", action="append", default=[], help="case entry for B's runs only")
    a = ap.parse_args()
    binaries = [os.path.abspath(b) for b in (a.bin_a, a.bin_b)]
    for b in binaries:
        if not os.access(b, os.X_OK):
            sys.exit(f"bench_side_by_side.py: {b} is not an executable")
    print("round  binary  wall_s  M_force_evals_per_s  steps  walls  rest_of_step  continuity  momentum")
    runs = []
    with tempfile.TemporaryDirectory() as tmp:
        for r in range(1, a.rounds + 1):
            order = list(zip("AB", binaries))
            if r % 2 == 0:
                order.reverse()  # ABBA...: neither binary always runs first
            for label, b in order:
                info = one_run(b, a, os.path.join(tmp, f"{label}{r}"), a.set_a if label == "A" else a.set_b)
                runs.append({"round": r, "binary": label, "path": b, "run": info})
                ts = info["time_shares"]
                print(f"{r:5d}  {label:6s}  {info['wall_seconds']:6.2f}  "
                      f"{info['particle_force_evaluations_per_second'] / 1e6:19.3f}  {info['steps']:5d}  "
                      f"{ts['walls']:5.3f}  {ts['rest_of_step']:12.3f}  {ts['continuity']:10.3f}  "
                      f"{ts['momentum']:8.3f}", flush=True)
        with open(os.path.join(tmp, "A1", "probes.csv"), "rb") as fa, open(os.path.join(tmp, "B1", "probes.csv"), "rb") as fb:
            same = fa.read() == fb.read()
        print("probes.csv of A and B:", "the same" if same else "different")
    if a.json:
        with open(a.json, "w") as f:
            json.dump({"case": a.case, "spacing": a.spacing, "end_time": a.end, "threads": a.threads,
                       "set_a": a.set_a, "set_b": a.set_b, "same_probes": same, "runs": runs}, f, indent=1)


if __name__ == "__main__":
    main()
