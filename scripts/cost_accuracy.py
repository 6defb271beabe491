#!/usr/bin/python3
"""Accuracy against cost of the standalone SPH solver on the bundled dam breaks.

Runs (with the hyflume program of BUILD_DIR, two threads, no snapshots):
  * the Zhou et al. (1999) dam break at H/dp = 20 ... 140 to T = t sqrt(g/H) = 5.1;
  * the Martin & Moyce (1952) 2:1 column at a/dp = 25, 50, 100 to the case's end, T = t sqrt(2g/a) = 6;
and plots, against the wall seconds per simulated second of each run, the errors that the
validation (docs/validation/dambreak) judges: the P1 impact time and the mean P1 over 3 <= T <= 5
(sensor centre and the lowered sensor of Adami et al. 2012) against the experiment (Buchner 2002),
the same quantities against the finest run (self-convergence), and the Martin & Moyce surge front
against the experiment. Writes cost_accuracy.png and results.json into docs/validation/cost_accuracy/
(its README.md is written by hand from them).

usage: cost_accuracy.py [--build build] [--work docs/validation/work/cost] [--threads 2]
                        [--zhou 20,30,50,70,100,140] [--mm 25,50,100]
Run it on an idle machine (the wall times are the cost axis). About 5 minutes with the defaults.
"""
import argparse
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)
from refdata import probes, refdata  # noqa: E402
from validate_dambreak import A_MM, G, H_ZHOU, first_two, impact_time, run, window_mean  # noqa: E402


def ints(text):
    return [int(v) for v in text.split(",") if v.strip()]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--work", default=os.path.join(ROOT, "docs", "validation", "work", "cost"))
    ap.add_argument("--out", default=os.path.join(ROOT, "docs", "validation", "cost_accuracy"))
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--zhou", type=ints, default=[20, 30, 50, 70, 100, 140])
    ap.add_argument("--mm", type=ints, default=[25, 50, 100])
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    os.makedirs(a.out, exist_ok=True)
    threads = [f"--threads={a.threads}"]
    norm = 1000 * G * H_ZHOU
    exp1 = refdata("dambreak_zhou_buchner_pressure_P1_exp.csv")
    Tx, Px = exp1["T_t_sqrt_g_over_H"], exp1["p1_over_rho_g_H"]
    exp = {"impact_T": impact_time(Tx, Px), "mean_3_5": window_mean(Tx, Px, 3, 5)}
    results = {"threads": a.threads, "zhou": {"experiment": exp}, "martin_moyce": {}}

    zhou = {}
    t_end = 5.1 / np.sqrt(G / H_ZHOU)
    for n in a.zhou:
        out = os.path.join(a.work, f"zhou_{n}")
        info = run(a.build, "dambreak_zhou.prm", out,
                   [f"SPH/Particle spacing={H_ZHOU / n}", "Time/Snapshot interval=0",
                    f"Time/End time={t_end:.4f}"], threads)
        d = probes(out)
        T = d["t"] * np.sqrt(G / H_ZHOU)
        r = {"status": info["status"], "wall_seconds_per_simulated_second": info["wall_seconds_per_simulated_second"],
             "wall_seconds": info["wall_seconds"], "fluid_particles": info["particles"]["fluid"],
             "steps": info["steps"]}
        for probe in ("P1", "P1_adami"):
            p = d[probe] / norm
            r[probe] = {"impact_T": impact_time(T, p), "mean_3_5": window_mean(T, p, 3, 5)}
            r[probe]["impact_error"] = r[probe]["impact_T"] / exp["impact_T"] - 1
            r[probe]["mean_error"] = r[probe]["mean_3_5"] / exp["mean_3_5"] - 1
        zhou[n] = r
        results["zhou"][str(n)] = r
    finest = max(a.zhou)
    for n in a.zhou:
        for probe in ("P1", "P1_adami"):
            ref = zhou[finest][probe]
            zhou[n][probe]["impact_vs_finest"] = zhou[n][probe]["impact_T"] / ref["impact_T"] - 1
            zhou[n][probe]["mean_vs_finest"] = zhou[n][probe]["mean_3_5"] / ref["mean_3_5"] - 1

    mm_exp = refdata("martin_moyce_1952_surge_front_a2.25in_pysph.csv")
    Te, Ze = first_two(mm_exp)
    sel = (Te >= 2) & (Te <= 5)
    mm = {}
    for n in a.mm:
        out = os.path.join(a.work, f"mm_{n}")
        info = run(a.build, "dambreak_martin_moyce.prm", out,
                   [f"SPH/Particle spacing={A_MM / n}", "Time/Snapshot interval=0"], threads)
        d = probes(out)
        T = d["t"] * np.sqrt(2 * G / A_MM)
        err = np.interp(Te[sel], T, d["front"] / A_MM) / Ze[sel] - 1
        mm[n] = {"status": info["status"], "wall_seconds_per_simulated_second": info["wall_seconds_per_simulated_second"],
                 "wall_seconds": info["wall_seconds"], "fluid_particles": info["particles"]["fluid"],
                 "front_error_max": float(np.max(np.abs(err))), "front_error_mean": float(np.mean(err))}
        results["martin_moyce"][str(n)] = mm[n]

    with open(os.path.join(a.out, "results.json"), "w") as f:
        json.dump(results, f, indent=1)

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.6))
    c = np.array([zhou[n]["wall_seconds_per_simulated_second"] for n in a.zhou])
    series = (("P1", "impact_error", "P1 impact time (centre)", "tab:blue", "o-"),
              ("P1", "mean_error", "mean P1, 3 ≤ T ≤ 5 (centre)", "tab:red", "s-"),
              ("P1_adami", "mean_error", "mean P1, 3 ≤ T ≤ 5 (lowered sensor)", "tab:orange", "^-"))
    for probe, key, label, color, style in series:
        ax1.plot(c, [100 * abs(zhou[n][probe][key]) for n in a.zhou], style, color=color, label=label)
    cm = np.array([mm[n]["wall_seconds_per_simulated_second"] for n in a.mm])
    ax1.plot(cm, [100 * mm[n]["front_error_max"] for n in a.mm], "d--", color="tab:green",
             label="Martin & Moyce front, worst point 2 ≤ T ≤ 5")
    for n, x in zip(a.zhou, c):
        ax1.annotate(f"{n}", (x, 100 * abs(zhou[n]["P1"]["mean_error"])), textcoords="offset points",
                     xytext=(3, 4), fontsize=7, color="tab:red")
    ax1.axhline(15, color="0.5", lw=0.8, ls=":")
    ax1.axhline(5, color="0.5", lw=0.8, ls=":")
    ax1.set_xscale("log")
    ax1.set_xlabel("wall seconds per simulated second (2 threads)")
    ax1.set_ylabel("|error| against the experiment [%]")
    ax1.set_title("against the experiments (labels: H/dp)", fontsize=9)
    ax1.grid(alpha=0.3, which="both")
    ax1.legend(fontsize=7)
    coarse = [n for n in a.zhou if n != finest]
    cc = np.array([zhou[n]["wall_seconds_per_simulated_second"] for n in coarse])
    for probe, key, label, color, style in (("P1", "impact_vs_finest", "P1 impact time (centre)", "tab:blue", "o-"),
                                            ("P1", "mean_vs_finest", "mean P1 (centre)", "tab:red", "s-"),
                                            ("P1_adami", "mean_vs_finest", "mean P1 (lowered sensor)", "tab:orange", "^-")):
        ax2.plot(cc, [max(100 * abs(zhou[n][probe][key]), 1e-2) for n in coarse], style, color=color, label=label)
    ax2.set_xscale("log")
    ax2.set_yscale("log")
    ax2.set_xlabel("wall seconds per simulated second (2 threads)")
    ax2.set_ylabel(f"|difference| from H/dp = {finest} [%]")
    ax2.set_title(f"self-convergence (Zhou dam break, against H/dp = {finest})", fontsize=9)
    ax2.grid(alpha=0.3, which="both")
    ax2.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "cost_accuracy.png"), dpi=120)
    plt.close(fig)
    for n in a.zhou:
        r = zhou[n]
        print(f"Zhou H/dp={n}: {r['wall_seconds_per_simulated_second']:.2f} s/s, impact {100 * r['P1']['impact_error']:+.1f} %, "
              f"mean P1 {100 * r['P1']['mean_error']:+.1f} %, P1_adami {100 * r['P1_adami']['mean_error']:+.1f} %")
    for n in a.mm:
        print(f"M&M a/dp={n}: {mm[n]['wall_seconds_per_simulated_second']:.2f} s/s, front max {100 * mm[n]['front_error_max']:.1f} %")


if __name__ == "__main__":
    main()
