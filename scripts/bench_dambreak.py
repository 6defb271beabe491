#!/usr/bin/python3
"""Benchmark of the standalone SPH solver on the Zhou et al. (1999) dam break (issue 2, section 6).

For H/dp = 60, 120, 240 it runs 1 s of physical time on all threads and reports wall seconds per
simulated second, steps, force evaluations, particle force evaluations per second, nanoseconds per
particle-neighbour interaction, the share of time in the neighbour search and peak memory per
particle; then it runs the first 0.2 s on 1 and on 2 threads to compare throughput. Nothing else may
run on the machine meanwhile (the script refuses to start when the load average is above 0.5,
unless --force).

usage: bench_dambreak.py [--build build] [--resolutions 60,120,240] [--out docs/performance/dambreak.json]
       bench_dambreak.py --motion-overhead [--repeat 7]
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)
from refdata import positive_int_list, probes, run_hyflume, run_info  # noqa: E402

import numpy as np  # noqa: E402


def run(build, out, h_over_dp, end, threads, extra=()):
    cmd = [os.path.join(build, "app", "hyflume"), "run", os.path.join(ROOT, "cases", "dambreak_zhou.prm"),
           "--out", out, "--threads", str(threads),
           "--set", f"SPH/Particle spacing={0.6 / h_over_dp}", "--set", f"Time/End time={end}",
           "--set", "Time/Snapshot interval=0", "--set", "Time/Probe interval=0.001"]
    for e in extra:
        cmd += ["--set", e]
    run_hyflume(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=False)
    return run_info(out)


def p1_accuracy(out):
    d = probes(out)
    T = d["t"] * np.sqrt(9.81 / 0.6)
    p = d["P1"] / (1000 * 9.81 * 0.6)
    i = int(np.argmax(p > 0.3))
    impact = float(T[i - 1] + (0.3 - p[i - 1]) * (T[i] - T[i - 1]) / (p[i] - p[i - 1])) if p[i] > 0.3 else float("nan")
    return impact


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--resolutions", default="60,120,240", type=positive_int_list)
    ap.add_argument("--out", default=os.path.join(ROOT, "docs", "performance", "dambreak.json"))
    ap.add_argument("--short", type=float, default=0.2, help="window of the 1-vs-2-thread runs [s]")
    ap.add_argument("--force", action="store_true")
    ap.add_argument("--repeat", type=int, default=7, help="rounds of the --motion-overhead variants (median of the per-round slowdowns kept)")
    ap.add_argument("--motion-overhead", action="store_true",
                    help="only measure the cost of moving walls and probes (issue 3, section 5)")
    a = ap.parse_args()
    load = os.getloadavg()[0]
    if load > 0.5 and not a.force:
        raise SystemExit(f"load average {load:.2f}: something else is running; refusing to time (--force)")
    threads = os.cpu_count()
    results = {"machine": os.uname().nodename, "cpus": threads, "runs": []}
    if a.motion_overhead:
        motion_overhead(a, threads)
        return
    with tempfile.TemporaryDirectory() as tmp:
        for n in a.resolutions:
            out = os.path.join(tmp, f"full_{n}")
            info = run(a.build, out, n, 1.0, threads)
            r = {k: info.get(k) for k in ("status", "steps", "force_evaluations", "wall_seconds",
                                           "wall_seconds_per_simulated_second", "particle_steps_per_second",
                                           "particle_force_evaluations_per_second", "ns_per_interaction",
                                           "neighbour_search_share", "time_shares", "neighbour_rebuilds",
                                           "peak_memory_bytes", "peak_memory_bytes_per_particle",
                                           "pair_interactions", "particles")}
            r["H_over_dp"] = n
            r["threads"] = threads
            r["P1_impact_T"] = p1_accuracy(out)
            short = {}
            for t in (1, threads):
                o = os.path.join(tmp, f"short_{n}_{t}")
                si = run(a.build, o, n, a.short, t)
                short[str(t)] = {"particle_force_evaluations_per_second": si["particle_force_evaluations_per_second"],
                                 "wall_seconds": si["wall_seconds"], "steps": si["steps"]}
            r["first_window"] = {"end_time": a.short, "by_threads": short}
            results["runs"].append(r)
            print(json.dumps(r, indent=1), flush=True)
    os.makedirs(os.path.dirname(a.out), exist_ok=True)
    with open(a.out, "w") as f:
        json.dump(results, f, indent=2)
    print(f"wrote {a.out}")


def motion_overhead(a, threads):
    """The same dam break (H/dp = 60, 0.5 s) with fixed walls; with the tank moving (a formula motion
    of amplitude 1e-9 m: the same flow, but every wall particle is placed and its kinematics
    evaluated at every stage); and moving plus 21 probes (10 gauges, 10 pressure points, one force
    segment), sampled at every step and every millisecond. Reports particle-steps per second and the
    overhead of each."""
    n, end = 60, 0.5
    probes = ["Probes/Gauges=" + "; ".join(f"g{k}: {0.1 + 0.3 * k:.2f}" for k in range(10)),
              "Probes/Pressure=" + "; ".join(f"p{k}: 3.22, {0.02 + 0.05 * k:.2f}" for k in range(10)),
              "Probes/Forces=wall: 3.22, 0, 3.22, 0.6"]
    variants = {"fixed": [], "moving": ["Tank motion/Type=formula", "Tank motion/Horizontal=1e-9*sin(t)"]}
    # The probes sampled at every step (the stress case), and every millisecond (about every second
    # step here; the validation runs sample every 0.5-10 ms).
    variants["moving_with_probes"] = variants["moving"] + probes + ["Time/Probe interval=1e-6"]
    variants["moving_with_probes_1ms"] = variants["moving"] + probes + ["Time/Probe interval=1e-3"]
    # This VM's speed jumps by up to 30 % between spells that last from seconds to minutes, so a
    # median over all runs of a variant can compare a fast spell with a slow one. The variants run
    # in turn (the order reversed every other round, to cancel a drift), and each variant's
    # slowdown is taken within its round, against the fixed-wall run of the same round; the median
    # over the rounds is reported (every round's rates are kept).
    rounds = []
    names = list(variants)
    with tempfile.TemporaryDirectory() as tmp:
        for rnd in range(a.repeat):
            this = {}
            for name in (names if rnd % 2 == 0 else names[::-1]):
                info = run(a.build, os.path.join(tmp, name), n, end, threads, variants[name])
                r = {k: info.get(k) for k in ("status", "steps", "wall_seconds", "particle_steps_per_second",
                                              "time_shares", "particles")}
                print(f"round {rnd + 1}", name, json.dumps(r), flush=True)
                this[name] = r
            rounds.append(this)
    out = {}
    for name in names:
        rs = sorted((rd[name] for rd in rounds), key=lambda r: r["particle_steps_per_second"])
        out[name] = dict(rs[len(rs) // 2],
                         rounds_particle_steps_per_second=[rd[name]["particle_steps_per_second"] for rd in rounds])
    for name in names[1:]:
        per_round = sorted(rd["fixed"]["particle_steps_per_second"] / rd[name]["particle_steps_per_second"] - 1
                           for rd in rounds)
        out[name]["slowdown"] = per_round[len(per_round) // 2]
        out[name]["rounds_slowdown"] = [rd["fixed"]["particle_steps_per_second"] / rd[name]["particle_steps_per_second"] - 1
                                        for rd in rounds]
    path = os.path.join(os.path.dirname(a.out), "motion_overhead.json")
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        json.dump(out, f, indent=2)
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
