#!/usr/bin/python3
"""Validation of the FNPT relaxation-zone wavemaker (cases/fnpt_relaxation.prm).

No paddle: a relaxation zone on [0, 1.5 wavelengths] blends eta and phi~ toward a Stokes
second-order wave after every step (Jacobsen, Fuhrman & Fredsoe 2012). d = 1 m, T = 2 s,
H = 0.12 m. Runs:
  * stokes_damping (the case): Stokes target, damping zone at the far end;
  * stokes_relax: the same with a relaxation zone toward still water as the far-end absorber;
  * airy_small: an Airy target of H = 0.01 m (linear regime), damping zone.
At 33 gauges from 9 to 25 m it takes the harmonics over 30-50 s and reports
  1. the first-harmonic height 2|B1| (mean along the flume) against the target H;
  2. the second harmonic |B2| against Stokes' bound amplitude for the measured first harmonic;
  3. the reflection coefficient in front of the absorber, from the first harmonic at all gauges by
     Mansard & Funke's (1980) least-squares split into incident and reflected waves.
Criteria: height within 2 % of the target, bound harmonic within 10 % of Stokes, reflection
below 2 % (issue 4's criterion for the damping zone).
Writes figures, results.json and README.md into docs/validation/fnpt_relaxation/.

Usage: /usr/bin/python3 scripts/validate_fnpt_relaxation.py [--hyflume build/app/hyflume] [--reuse]
"""
import argparse
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from fnpt_validation import harmonics, mansard_funke, run_case, stokes_a2, wavenumber  # noqa: E402


ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CASE = os.path.join(ROOT, "cases", "fnpt_relaxation.prm")
OUT = os.path.join(ROOT, "docs", "validation", "fnpt_relaxation")
D, T, H = 1.0, 2.0, 0.12
OMEGA = 2 * math.pi / T
K = wavenumber(OMEGA, D)
T0, T1 = 30.0, 50.0


def gauge_positions():
    with open(CASE) as f:
        for line in f:
            if line.strip().startswith("set Gauges"):
                return {a.split(":")[0].strip(): float(a.split(":")[1]) for a in line.split("=", 1)[1].split(";")}
    raise RuntimeError("no gauges in the case")


def analyse(p, gauges, H_target):
    xs = np.array(list(gauges.values()))
    B = np.array([harmonics(p["t"], p[n], OMEGA, T0, T1) for n in gauges])
    a1 = np.abs(B[:, 0])
    zi, zr = mansard_funke(B[:, 0], xs, K)
    a2 = np.abs(B[:, 1])
    a2_stokes = stokes_a2(zi, K, D)
    return {"x": xs.tolist(), "a1": a1.tolist(), "a2": a2.tolist(), "H_mean": float(2 * a1.mean()),
            "H_incident": float(2 * zi), "height_error": float(2 * zi / H_target - 1),
            "H_spread": float((a1.max() - a1.min()) / (a1.max() + a1.min())), "reflection": float(zr / zi),
            "a2_mean": float(a2.mean()), "a2_stokes": a2_stokes, "a2_over_stokes": float(a2.mean() / a2_stokes)}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--hyflume", default=os.path.join(ROOT, "build", "app", "hyflume"))
    ap.add_argument("--work", default=os.path.join(ROOT, "runs", "validate_fnpt_relaxation"))
    ap.add_argument("--reuse", action="store_true", help="analyse the runs already in --work")
    args = ap.parse_args()
    os.makedirs(OUT, exist_ok=True)
    gauges = gauge_positions()
    variants = {
        "stokes_damping": ([], H),
        "stokes_relax": (["Absorption/Damping zone/Length=0", "Absorption/Relaxation zone/Length=10.4"], H),
        "airy_small": (["Wavemaker/Order=1", "Wavemaker/Wave height=0.01"], 0.01),
    }
    res = {"reference": {"k": K, "kh": K * D, "wavelength": 2 * math.pi / K, "window": [T0, T1]}}
    probes = {}
    for name, (sets, Ht) in variants.items():
        js, p = run_case(args.hyflume, CASE, os.path.join(args.work, name), sets + [f"Case/Name=fnpt_relaxation_{name}"],
                         args.reuse)
        probes[name] = p
        res[name] = analyse(p, gauges, Ht) | {"H_target": Ht, "status": js["status"], "wall_seconds": js["wall_seconds"]}
    c = res["stokes_damping"]
    checks = {"first-harmonic (incident) height within 2 % of the target": abs(c["height_error"]) < 0.02,
              "second harmonic within 10 % of Stokes for the measured first harmonic": abs(c["a2_over_stokes"] - 1) < 0.10,
              "reflection coefficient in front of the damping zone below 2 %": c["reflection"] < 0.02,
              "linear (Airy) target: height within 2 %": abs(res["airy_small"]["height_error"]) < 0.02}
    res["checks"] = {k: bool(v) for k, v in checks.items()}
    with open(os.path.join(OUT, "results.json"), "w") as f:
        json.dump(res, f, indent=2)

    fig, ax = plt.subplots(3, 1, figsize=(9, 9))
    p = probes["stokes_damping"]
    for n in ("g00", "g16", "g32"):
        ax[0].plot(p["t"], p[n], lw=0.8, label=f"x = {gauges[n]:g} m")
    ax[0].set_xlabel("t [s]")
    ax[0].set_ylabel("eta [m]")
    ax[0].set_title("Stokes second-order target H = 0.12 m, T = 2 s, from a relaxation zone on [0, 7.8] m", fontsize=9)
    ax[0].legend(fontsize=8, ncol=3)
    for name, st, lab in (("stokes_damping", "r-", "Stokes target, damping zone"),
                          ("stokes_relax", "b--", "Stokes target, relaxation absorber"),
                          ("airy_small", "g:", "Airy target H = 0.01 m, damping zone")):
        r = res[name]
        ax[1].plot(r["x"], 2 * np.array(r["a1"]) / r["H_target"], st, label=lab)
        if name != "airy_small":
            ax[2].plot(r["x"], np.array(r["a2"]) / r["a2_stokes"], st, label=lab)
    ax[1].axhline(1, color="k", lw=0.8)
    ax[1].set_ylabel("2 |B1| / H target")
    ax[1].legend(fontsize=8)
    ax[2].axhline(1, color="k", lw=0.8)
    ax[2].set_ylabel("|B2| / Stokes a2")
    ax[2].set_xlabel("x [m]")
    ax[2].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(OUT, "harmonics.png"), dpi=120)

    rows = "\n".join(
        f"| {lab} | {r['H_incident'] * 1e3:.2f} mm ({100 * r['height_error']:+.2f} %) | {100 * r['H_spread']:.2f} % | "
        f"{100 * r['reflection']:.2f} % | " + (f"{r['a2_mean'] * 1e3:.3f} mm ({r['a2_over_stokes']:.3f} x Stokes)" if name != "airy_small" else "-")
        + f" | {r['wall_seconds']:.0f} s |"
        for name, lab in (("stokes_damping", "Stokes H = 0.12 m, damping zone (the case)"),
                          ("stokes_relax", "Stokes H = 0.12 m, relaxation zone toward still water"),
                          ("airy_small", "Airy H = 0.01 m, damping zone"))
        for r in [res[name]])
    with open(os.path.join(OUT, "README.md"), "w") as fo:
        fo.write(f"""# FNPT relaxation-zone wavemaker (cases/fnpt_relaxation.prm)

No paddle: a relaxation zone on [0, 1.5 wavelengths] = [0, {1.5 * 2 * math.pi / K:.2f}] m blends eta and phi~ toward the
target wave after every step, chi <- (1 - w) chi + w chi_target, w = (exp(s^3.5) - 1)/(e - 1) (Jacobsen,
Fuhrman & Fredsoe 2012), with s = 1 at the upstream wall. d = 1 m, T = 2 s (kh = {K * D:.3f}), 180 x 6 Q2 cells
(0.1 m nodes), RK4 at T/50, 4 s ramp. Harmonics by least squares over {T0:.0f}-{T1:.0f} s at 33 gauges from 9 to 25 m;
incident height and reflection coefficient by Mansard & Funke's (1980) least-squares split of the first
harmonic over all gauges; the bound second harmonic against Stokes theory (Dean & Dalrymple 1984 §11)
for the measured incident first harmonic. Generated by `scripts/validate_fnpt_relaxation.py`.

| run | incident height (vs target) | modulation of the first harmonic along x | reflection coefficient | second harmonic | wall time |
|---|---|---|---|---|---|
{rows}

Criteria: {'; '.join(f"{k}: {'met' if v else '**not met**'}" for k, v in checks.items())}.
""")
    print(json.dumps({k: (v if not isinstance(v, dict) else {kk: vv for kk, vv in v.items() if not isinstance(vv, list)})
                      for k, v in res.items()}, indent=2))
    return 0 if all(checks.values()) else 1


if __name__ == "__main__":
    sys.exit(main())
