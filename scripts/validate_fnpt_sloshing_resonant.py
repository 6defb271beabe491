#!/usr/bin/python3
"""Validation of the FNPT resonant sloshing tank (cases/fnpt_sloshing_resonant.prm; the tank of
the SPH case cases/sloshing_resonant.prm, seed thesis §5.3.3).

Tank L = 1 m, depth d = 0.163 m, x_T = a sin(omega_1 t) from rest at the first natural frequency.
Reference: the linear modal solution (Faltinsen 1978; `hyflume reference sloshing`,
waves::LinearSloshingTank, exact at resonance: the first mode grows linearly in t).
  1. At a = 0.03 d / 100 (linear regime) the left-wall elevation over 0-10 s must follow the linear
     resonant growth within 2 % normalised L2 (the criterion of the linear sloshing case).
  2. At the case amplitude a = 0.03 d the growth of the left-wall elevation is measured per forcing
     period (crest, trough, first-harmonic amplitude) against linear theory, and the time when the
     two part by more than 10 % is reported (no pass/fail: linear theory has no saturation).
Writes figures, results.json and README.md into docs/validation/fnpt_sloshing_resonant/.

Usage: /usr/bin/python3 scripts/validate_fnpt_sloshing_resonant.py [--hyflume build/app/hyflume]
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
from fnpt_validation import run_case, sloshing_reference  # noqa: E402


ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CASE = os.path.join(ROOT, "cases", "fnpt_sloshing_resonant.prm")
OUT = os.path.join(ROOT, "docs", "validation", "fnpt_sloshing_resonant")
G, L, D, OMEGA, A, T_END = 9.81, 1.0, 0.163, 3.807776, 0.00489, 10.0
T = 2 * math.pi / OMEGA


REUSE = False  # --reuse: analyse runs already in --work


def run(hyflume, out, sets):
    # The case amplitude may stop on breaking (exit code 3): analysed, not an error here.
    return run_case(hyflume, CASE, out, sets, REUSE, check=False)


def reference(hyflume, a, x=0.0, dt=0.005):
    return sloshing_reference(hyflume, L, D, a, OMEGA, x, T_END, dt)


def per_period(t, y):
    """Crest, trough and first-harmonic amplitude (least squares at OMEGA) in each forcing period."""
    out = []
    for k in range(int(t[-1] / T)):
        m = (t >= k * T) & (t < (k + 1) * T)
        tt, yy = t[m], y[m]
        M = np.vstack([np.ones_like(tt), np.cos(OMEGA * tt), np.sin(OMEGA * tt)]).T
        c = np.linalg.lstsq(M, yy, rcond=None)[0]
        out.append({"period": k + 1, "crest": float(yy.max()), "trough": float(yy.min()), "a1": float(math.hypot(c[1], c[2]))})
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--hyflume", default=os.path.join(ROOT, "build", "app", "hyflume"))
    ap.add_argument("--work", default=os.path.join(ROOT, "runs", "validate_fnpt_sloshing_resonant"))
    ap.add_argument("--reuse", action="store_true", help="analyse the runs already in --work")
    args = ap.parse_args()
    global REUSE
    REUSE = args.reuse
    os.makedirs(OUT, exist_ok=True)
    res = {"reference": {"omega": OMEGA, "kh": math.pi * D / L, "period": T, "a": A}}

    a_small = A / 100
    js, p = run(args.hyflume, os.path.join(args.work, "small"),
                [f"Geometry/Tank motion/Amplitude={a_small}", "Time/Snapshot interval=0", "Case/Name=fnpt_sloshing_resonant_small"])
    ref = reference(args.hyflume, a_small)
    eta_s = np.interp(ref["t"], p["t"], p["left_wall"])
    err = float(np.linalg.norm(eta_s - ref["eta"]) / np.linalg.norm(ref["eta"]))
    res["small"] = {"a": a_small, "L2_error": err, "status": js["status"], "wall_seconds": js["wall_seconds"]}

    jf, pf = run(args.hyflume, os.path.join(args.work, "case"), ["Time/Snapshot interval=0.25"])
    reff = reference(args.hyflume, A)
    t = reff["t"][reff["t"] <= pf["t"][-1]]
    lin = reff["eta"][: len(t)]
    eta = np.interp(t, pf["t"], pf["left_wall"])
    pp_f, pp_l = per_period(t, eta), per_period(t, lin)
    part = next((q["period"] for q, r in zip(pp_f, pp_l) if abs(q["crest"] / r["crest"] - 1) > 0.1), None)
    res["case"] = {"status": jf["status"], "exit_code": jf["exit_code"], "message": jf.get("message", ""),
                   "end_time": float(pf["t"][-1]), "per_period_fnpt": pp_f, "per_period_linear": pp_l,
                   "first_period_crest_differs_by_10pct": part,
                   "max_crest": float(eta.max()), "max_crest_over_depth": float(eta.max() / D),
                   "min_trough": float(eta.min()), "max_slope": float(pf["max_slope"].max()),
                   "max_crest_ratio": float(pf["crest_ratio"].max()), "mass_drift": float(np.abs(pf["volume"]).max()),
                   "wall_seconds": jf["wall_seconds"]}
    checks = {"linear resonant growth within 2 % normalised L2 (a = 0.03 d / 100)": err < 0.02,
              "case amplitude runs without a solver failure (exit 0, or 3 with a breaking report)": jf["exit_code"] in (0, 3)}
    res["checks"] = {k: bool(v) for k, v in checks.items()}
    with open(os.path.join(OUT, "results.json"), "w") as f:
        json.dump(res, f, indent=2)

    fig, ax = plt.subplots(2, 1, figsize=(9, 6.5), sharex=True)
    ax[0].plot(ref["t"], ref["eta"] / a_small, "k-", lw=1.2, label="linear analytic")
    ax[0].plot(ref["t"], eta_s / a_small, "r--", lw=0.9, label="FNPT")
    ax[0].set_ylabel("eta(0, t) / a")
    ax[0].set_title(f"a = {a_small:.3g} m (linear regime): L2 error {100 * err:.2f} %", fontsize=9)
    ax[0].legend(fontsize=8, loc="upper left")
    ax[1].plot(t, lin / D, "k-", lw=1.2, label="linear analytic")
    ax[1].plot(t, eta / D, "r-", lw=0.9, label="FNPT")
    ax[1].set_ylabel("eta(0, t) / d")
    ax[1].set_xlabel("t [s]")
    ax[1].set_title(f"a = 0.03 d (case): crest {eta.max() / D:.2f} d, trough {eta.min() / D:.2f} d", fontsize=9)
    ax[1].legend(fontsize=8, loc="upper left")
    fig.suptitle("FNPT resonant sloshing, L = 1 m, d = 0.163 m, omega = omega_1: left-wall elevation", fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(OUT, "left_wall.png"), dpi=120)

    rows = "\n".join(f"| {q['period']} | {q['crest'] / D:.3f} | {q['trough'] / D:.3f} | {q['a1'] / D:.3f} | "
                     f"{r['crest'] / D:.3f} | {r['trough'] / D:.3f} | {r['a1'] / D:.3f} |" for q, r in zip(pp_f, pp_l))
    c = res["case"]
    with open(os.path.join(OUT, "README.md"), "w") as fo:
        fo.write(f"""# FNPT resonant sloshing (cases/fnpt_sloshing_resonant.prm)

The tank of the SPH case `cases/sloshing_resonant.prm` (seed thesis §5.3.3): L = 1 m, d = 0.163 m
(kh = {math.pi * D / L:.3f}), x_T = a sin(omega_1 t) from rest, omega_1 = {OMEGA} rad/s, a = 0.03 d. FNPT in
the tank frame, 80 x 6 Q2 cells (surface-clustered layers), RK4 at T/200. Reference: the linear
modal solution (400 modes, `hyflume reference sloshing`), exact at resonance, where the first
mode grows linearly in time. Generated by `scripts/validate_fnpt_sloshing_resonant.py`.

**Linear regime** (a = {a_small:.3g} m): left-wall elevation within {100 * err:.2f} % normalised L2 of the
linear solution over 0-10 s (criterion 2 %, as for the linear sloshing case).

**Case amplitude** (a = 0.03 d): run status `{c['status']}` (exit code {c['exit_code']}) at t = {c['end_time']:.2f} s.
Left-wall elevation per forcing period, over d:

| period | FNPT crest | FNPT trough | FNPT first harmonic | linear crest | linear trough | linear first harmonic |
|---|---|---|---|---|---|---|
{rows}

The FNPT crest departs from linear theory by more than 10 % in period {part}. In this shallow tank
the resonant wave steepens into a travelling bore-like crest: crests grow faster than linear theory
(up to {c['max_crest_over_depth']:.2f} d) while troughs stay shallower; the first harmonic itself follows the
linear growth within {100 * max(abs(q['a1'] / r['a1'] - 1) for q, r in zip(pp_f, pp_l)):.1f} % over these periods (the nonlinearity shows in the
higher harmonics: crest-trough asymmetry); largest
surface slope {c['max_slope']:.2f}, largest crest ratio u/c {c['max_crest_ratio']:.2f}. There are no
digitised seed or experimental data for this case here; the SPH case of the same tank can be
compared gauge by gauge (`left` 0.02 m, `right` 0.98 m; `left_wall` is on the wall).
All checks: {'passed' if all(checks.values()) else 'FAILED: ' + ', '.join(k for k, v in checks.items() if not v)}.
""")
    print(json.dumps(res["checks"], indent=2), json.dumps({k: v for k, v in c.items() if not k.startswith("per_")}, indent=2))
    return 0 if all(checks.values()) else 1


if __name__ == "__main__":
    sys.exit(main())
