#!/usr/bin/python3
"""Validation of the FNPT flume over bathymetry: the Beji & Battjes (1993) submerged bar
(cases/fnpt_bar.prm) against the experiment (../shared/refdata/beji_battjes1993_submerged_bar_gauges_exp.csv,
gauges WG4-WG11, digitised; set-up in ../shared/refdata/README.md).

The experiment's time origin is not that of the model, so one time shift tau (model t = t_exp + tau,
|tau| <= T/2) is fitted at WG4 (least squares) and applied to every gauge; the gauges' relative
phases are then the model's. Per gauge: the normalised RMS difference over the data window
(||eta_FNPT - eta_exp|| / ||eta_exp||) and the amplitudes of the first three harmonics of
omega = 2 pi/T from the data window (least squares, about 3 periods) of both records.
No pass/fail criterion is set in issue 4 for this case; the numbers are reported.
Writes figures, results.json and README.md into docs/validation/fnpt_bar/.

Usage: /usr/bin/python3 scripts/validate_fnpt_bar.py [--hyflume build/app/hyflume]
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
from refdata import run_hyflume  # noqa: E402
CASE = os.path.join(ROOT, "cases", "fnpt_bar.prm")
REF = os.path.join(ROOT, "..", "shared", "refdata", "beji_battjes1993_submerged_bar_gauges_exp.csv")
OUT = os.path.join(ROOT, "docs", "validation", "fnpt_bar")
T = 2.02
OMEGA = 2 * math.pi / T
GAUGES = ["WG4", "WG5", "WG6", "WG7", "WG8", "WG9", "WG10", "WG11"]


def read_csv(path):
    with open(path) as f:
        rows = [r for r in csv.reader(f) if r and not r[0].startswith("#")]
    return rows[0], rows[1:]


def experiment():
    head, rows = read_csv(REF)
    data = {}
    for g, x, t, e in rows:
        data.setdefault(g, {"x": float(x), "t": [], "eta": []})
        data[g]["t"].append(float(t))
        data[g]["eta"].append(float(e) / 100.0)  # cm -> m
    for g in data:
        data[g]["t"] = np.array(data[g]["t"])
        data[g]["eta"] = np.array(data[g]["eta"])
        o = np.argsort(data[g]["t"])
        data[g]["t"], data[g]["eta"] = data[g]["t"][o], data[g]["eta"][o]
    return data


def harmonics(t, y):
    cols = [np.ones_like(t)]
    for j in (1, 2, 3):
        cols += [np.cos(j * OMEGA * t), np.sin(j * OMEGA * t)]
    c = np.linalg.lstsq(np.vstack(cols).T, y, rcond=None)[0]
    return [float(math.hypot(c[2 * j - 1], c[2 * j])) for j in (1, 2, 3)]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--hyflume", default=os.path.join(ROOT, "build", "app", "hyflume"))
    ap.add_argument("--work", default=os.path.join(ROOT, "runs", "validate_fnpt_bar"))
    ap.add_argument("--reuse", action="store_true", help="analyse the run already in --work")
    args = ap.parse_args()
    os.makedirs(OUT, exist_ok=True)
    out = os.path.join(args.work, "run")
    cmd = [args.hyflume, "run", CASE, "--out", out, "--set", "Time/Snapshot interval=0"]
    if not (args.reuse and os.path.exists(os.path.join(out, "run.json"))):
        print("$", " ".join(cmd))
        run_hyflume(cmd, check=True, stdout=subprocess.DEVNULL)
    with open(os.path.join(out, "run.json")) as f:
        js = json.load(f)
    head, rows = read_csv(os.path.join(out, "probes.csv"))
    data = np.array([[float(v) for v in r] for r in rows])
    p = {h: data[:, i] for i, h in enumerate(head)}
    exp = experiment()

    def model_at(g, t):
        return np.interp(t, p["t"], p[g])

    taus = np.linspace(-T / 2, T / 2, 1011)
    e4 = exp["WG4"]
    cost = [np.sum((model_at("WG4", e4["t"] + tau) - e4["eta"]) ** 2) for tau in taus]
    tau = float(taus[int(np.argmin(cost))])
    res = {"time_shift_tau": tau, "status": js["status"], "wall_seconds": js["wall_seconds"], "gauges": {}}
    for g in GAUGES:
        e = exp[g]
        m = model_at(g, e["t"] + tau)
        te = e["t"]
        # Harmonics by least squares on the digitised sample times themselves (no interpolation,
        # which would clip the sparsely sampled crests), the model sampled at the same times.
        he = harmonics(te, e["eta"])
        hm = harmonics(te, m)
        res["gauges"][g] = {"x": e["x"], "nrms": float(np.linalg.norm(m - e["eta"]) / np.linalg.norm(e["eta"])),
                            "a_exp": he, "a_fnpt": hm,
                            "a_ratio": [hm[j] / he[j] for j in range(3)],
                            "window": [float(te[0]), float(te[-1])]}
    with open(os.path.join(OUT, "results.json"), "w") as f:
        json.dump(res, f, indent=2)

    fig, ax = plt.subplots(4, 2, figsize=(11, 10), sharex=True)
    for i, g in enumerate(GAUGES):
        a = ax[i % 4][i // 4]
        e = exp[g]
        tt = np.linspace(e["t"][0], e["t"][-1], 600)
        a.plot(e["t"], e["eta"] * 100, "ko", ms=2.5, label="experiment (Beji & Battjes 1993)")
        a.plot(tt, model_at(g, tt + tau) * 100, "r-", lw=1, label="FNPT")
        a.set_title(f"{g}, x = {e['x']} m: NRMS {100 * res['gauges'][g]['nrms']:.0f} %", fontsize=9)
        a.set_ylabel("eta [cm]")
        if i == 0:
            a.legend(fontsize=7)
    ax[3][0].set_xlabel("t (experiment) [s]")
    ax[3][1].set_xlabel("t (experiment) [s]")
    fig.tight_layout()
    fig.savefig(os.path.join(OUT, "gauges.png"), dpi=110)

    fig, ax = plt.subplots(figsize=(8, 4))
    xs = [res["gauges"][g]["x"] for g in GAUGES]
    for j, c in zip(range(3), "brg"):
        ax.plot(xs, [res["gauges"][g]["a_exp"][j] * 100 for g in GAUGES], c + "o", label=f"experiment, harmonic {j + 1}")
        ax.plot(xs, [res["gauges"][g]["a_fnpt"][j] * 100 for g in GAUGES], c + "-", label=f"FNPT, harmonic {j + 1}")
    ax2 = ax.twinx()
    xb = np.linspace(0, 22, 300)
    hb = np.interp(xb, [0, 6, 12, 14, 17, 30], [0.4, 0.4, 0.1, 0.1, 0.4, 0.4])
    ax2.fill_between(xb, -hb, -0.45, color="0.85")
    ax2.set_ylim(-0.45, 0.5)
    ax2.set_yticks([])
    ax.set_xlabel("x [m]")
    ax.set_ylabel("harmonic amplitude [cm]")
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(os.path.join(OUT, "harmonics.png"), dpi=120)

    rows = "\n".join(
        f"| {g} | {res['gauges'][g]['x']} | {100 * res['gauges'][g]['nrms']:.0f} % | "
        + " | ".join(f"{res['gauges'][g]['a_fnpt'][j] * 100:.3f} / {res['gauges'][g]['a_exp'][j] * 100:.3f}" for j in range(3)) + " |"
        for g in GAUGES)
    with open(os.path.join(OUT, "README.md"), "w") as fo:
        fo.write(f"""# FNPT flume over the Beji & Battjes (1993) submerged bar (cases/fnpt_bar.prm)

Regular waves T = {T} s, H = 2 cm in 0.4 m depth over the bar (crest depth 0.1 m, 12-14 m; set-up
of `../shared/refdata/README.md`); second-order piston generation with the paddle mapped into the mesh,
600 x 6 Q2 cells (0.025 m nodes, surface-clustered layers), RK4 at T/60, damping zone from 22 m.
Experiment: the digitised gauges WG4-WG11 of `../shared/refdata/beji_battjes1993_submerged_bar_gauges_exp.csv`.
Generated by `scripts/validate_fnpt_bar.py`; run status `{js['status']}`, {js['wall_seconds']:.0f} s wall.

The experimental time origin is unknown; one shift tau = {tau:+.3f} s (model t = t_exp + tau) is fitted
at WG4 and used for all gauges. NRMS = ||eta_FNPT - eta_exp|| / ||eta_exp|| over the data window
(about three periods). Harmonic amplitudes [cm], FNPT / experiment: least-squares fits of the
mean and harmonics 1-3 at the digitised sample times (about 68 irregular points per gauge, 11 per
period), the model sampled at the same times, so both carry the same aliasing of the higher
harmonics:

| gauge | x [m] | NRMS | a1 | a2 | a3 |
|---|---|---|---|---|---|
{rows}

Issue 4 sets no pass/fail criterion for this case. The digitised record is short (three periods)
and sparse (about 11 points per period), so the crests of the steep lee-side waves fall between
points and the NRMS is dominated by small time offsets of the steep fronts (`gauges.png`); the
harmonic amplitudes are the more robust comparison. The incident height is the nominal 2 cm of the experiment through the
transfer function (no tuning to WG4).
""")
    print(json.dumps(res, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
