#!/usr/bin/python3
"""Validation of the FNPT linear sloshing tank (cases/fnpt_sloshing_linear.prm; the tank of the
SPH case cases/sloshing_linear.prm).

Tank L = 2 m, depth d = 1 m, moved horizontally x_T = a sin(omega t) from rest at
omega = 0.7 omega_1. Reference: the linear analytic modal solution (Faltinsen 1978; seed thesis
eqs. 5.6-5.9), printed by `hyflume reference sloshing` (waves::LinearSloshingTank, tested in
tests/waves against independent references), with 400 odd modes.
Runs the case at a = 0.0005 m and a = 0.005 m (small amplitude, a/d = 0.05 % and 0.5 %) and at the
case amplitude a = 0.05 m (a/d = 5 %, nonlinear: wall elevation ~0.15 m, kA ~ 0.2), and compares
the left-wall elevation over 0-10 s by the normalised L2 error
    E = ||eta_FNPT - eta_lin||_2 / ||eta_lin||_2.
Criterion (issue 4): E < 2 % at small amplitude (checked at both small amplitudes).
Writes figures, results.json and README.md into docs/validation/fnpt_sloshing_linear/.

Usage: /usr/bin/python3 scripts/validate_fnpt_sloshing_linear.py [--hyflume build/app/hyflume]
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
CASE = os.path.join(ROOT, "cases", "fnpt_sloshing_linear.prm")
OUT = os.path.join(ROOT, "docs", "validation", "fnpt_sloshing_linear")
G, L, D, OMEGA, T_END = 9.81, 2.0, 1.0, 2.629205, 10.0
OMEGA1 = math.sqrt(G * math.pi / L * math.tanh(math.pi * D / L))


REUSE = False  # --reuse: analyse runs already in --work


def run(hyflume, out, sets):
    return run_case(hyflume, CASE, out, sets, REUSE)


def reference(hyflume, a, x, dt=0.005):
    return sloshing_reference(hyflume, L, D, a, OMEGA, x, T_END, dt)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--hyflume", default=os.path.join(ROOT, "build", "app", "hyflume"))
    ap.add_argument("--work", default=os.path.join(ROOT, "runs", "validate_fnpt_sloshing_linear"))
    ap.add_argument("--reuse", action="store_true", help="analyse the runs already in --work")
    args = ap.parse_args()
    global REUSE
    REUSE = args.reuse
    os.makedirs(OUT, exist_ok=True)
    res = {"reference": {"omega": OMEGA, "omega_1": OMEGA1, "omega_over_omega1": OMEGA / OMEGA1,
                         "modes": 400, "source": "hyflume reference sloshing (waves::LinearSloshingTank)"}}
    runs = {}
    for a in (0.0005, 0.005, 0.05):
        js, p = run(args.hyflume, os.path.join(args.work, f"a{a}"),
                    [f"Geometry/Tank motion/Amplitude={a}", "Time/Snapshot interval=0", f"Case/Name=fnpt_sloshing_a{a}"])
        out = {"status": js["status"], "wall_seconds": js["wall_seconds"]}
        for gauge, x in (("left_wall", 0.0), ("left", 0.05)):
            ref = reference(args.hyflume, a, x)
            eta = np.interp(ref["t"], p["t"], p[gauge])
            err = np.linalg.norm(eta - ref["eta"]) / np.linalg.norm(ref["eta"])
            out[gauge] = {"x": x, "L2_error": float(err), "max_abs_fnpt": float(np.abs(eta).max()),
                          "max_abs_linear": float(np.abs(ref["eta"]).max()),
                          "crest_fnpt": float(eta.max()), "trough_fnpt": float(eta.min())}
            runs[(a, gauge)] = (ref["t"], eta, ref["eta"])
        out["mass_drift"] = float(np.abs(p["volume"]).max())
        res[f"a={a}"] = out
    checks = {f"left-wall elevation within 2 % normalised L2 of linear theory, a = {a} m":
              res[f"a={a}"]["left_wall"]["L2_error"] < 0.02 for a in (0.0005, 0.005)}
    checks["case amplitude (a = 0.05 m) runs to the end"] = res["a=0.05"]["status"] == "ok"
    res["checks"] = {k: bool(v) for k, v in checks.items()}
    with open(os.path.join(OUT, "results.json"), "w") as f:
        json.dump(res, f, indent=2)

    fig, ax = plt.subplots(3, 1, figsize=(9, 8), sharex=True)
    for i, a in enumerate((0.0005, 0.005, 0.05)):
        t, eta, lin = runs[(a, "left_wall")]
        ax[i].plot(t, lin / a, "k-", lw=1.2, label="linear analytic (400 modes)")
        ax[i].plot(t, eta / a, "r--", lw=0.9, label="FNPT")
        ax[i].set_ylabel("eta(0, t) / a")
        ax[i].set_title(f"a = {a} m (a/d = {a / D:.2%}): normalised L2 error {100 * res[f'a={a}']['left_wall']['L2_error']:.2f} %",
                        fontsize=9)
        ax[i].legend(loc="lower left", fontsize=8)
    ax[2].set_xlabel("t [s]")
    fig.suptitle("FNPT sloshing, L = 2 m, d = 1 m, omega = 0.7 omega_1: left-wall elevation", fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(OUT, "left_wall.png"), dpi=120)

    rows = "\n".join(
        f"| {a} | {a / D:.2%} | {100 * res[f'a={a}']['left_wall']['L2_error']:.2f} % | {100 * res[f'a={a}']['left']['L2_error']:.2f} % | "
        f"{res[f'a={a}']['left_wall']['crest_fnpt'] / a:.3f} / {res[f'a={a}']['left_wall']['trough_fnpt'] / a:.3f} | "
        f"{res[f'a={a}']['left_wall']['max_abs_linear'] / a:.3f} | {res[f'a={a}']['wall_seconds']:.0f} s |"
        for a in (0.0005, 0.005, 0.05))
    with open(os.path.join(OUT, "README.md"), "w") as fo:
        fo.write(f"""# FNPT linear sloshing (cases/fnpt_sloshing_linear.prm)

The tank of the SPH case `cases/sloshing_linear.prm` (seed thesis §5.4.1): L = 2 m, d = 1 m,
x_T = a sin(omega t) from rest, omega = {OMEGA} rad/s = {OMEGA / OMEGA1:.3f} omega_1. FNPT in the tank
frame (body force -x_T''), 80 x 12 Q2 cells with surface-clustered layers, RK4 at T/200.
Reference: the linear modal solution with 400 odd modes (`hyflume reference sloshing`), which
starts impulsively like the FNPT run. Generated by `scripts/validate_fnpt_sloshing_linear.py`.

| a [m] | a/d | L2 error, wall x = 0 | L2 error, gauge `left` x = 0.05 m | FNPT crest / trough at the wall, /a | linear max at the wall, /a | wall time |
|---|---|---|---|---|---|---|
{rows}

Criterion (issue 4): normalised L2 error of the left-wall elevation below 2 % at small amplitude.
All checks: {'passed' if all(checks.values()) else 'FAILED: ' + ', '.join(k for k, v in checks.items() if not v)}.

At the case amplitude a = 0.05 m the response (~0.15 m at the wall, k_1 A ~ 0.2) is nonlinear:
crests are higher than troughs and the L2 difference from linear theory is the nonlinear
effect, not an error (the SPH case uses the same amplitude): from a = 0.005 m to 0.05 m it grows
by a factor {res['a=0.05']['left_wall']['L2_error'] / res['a=0.005']['left_wall']['L2_error']:.1f}, i.e. in proportion to a, as a second-order effect does. The impulsive start excites every
odd mode with a wall amplitude decaying only like n^-1.5; with uniform layers the decay
e^(-k_n|z|) of the high modes is under-resolved and the error at the wall stalls at 1.9 % (80 x 8,
a = 0.0005 m, independent of dx and dt); surface-clustered layers bring it to the values above.
The gauges have the same names and positions as the SPH case (`left` 0.05 m, `right` 1.95 m), plus
`left_wall`/`right_wall` on the walls.
""")
    print(json.dumps(res, indent=2))
    return 0 if all(checks.values()) else 1


if __name__ == "__main__":
    sys.exit(main())
