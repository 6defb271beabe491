#!/usr/bin/python3
"""Validation of the FNPT solver on the closed-tank standing wave (cases/fnpt_standing_wave.prm).

Runs the case with `hyflume run` and checks, against independent references:
  1. small amplitude (kA = 0.003): the period against linear theory, omega^2 = g k tanh(kh),
     within 0.1 %;
  2. kA = 0.15: the nonlinear frequency shift omega/omega_0 - 1 against Tadjbakhsh & Keller
     (1960), (kA)^2 (9 T^-4 - 12 T^-2 - 3 - 2 T^2)/64, within 2 %. The formula is checked here by
     an independent Poincare-Lindstedt expansion (scripts/standing_wave_theory.py), which also
     gives the fifth-order term and the consistent initial surface (so that no spurious free
     modes are excited); omega_0 is the small-amplitude run's own frequency, so the spatial
     discretisation error cancels in the shift;
  3. both runs: the water volume conserved to 1e-10 of the still-water volume and the energy
     drift below 0.1 % over 20 periods.
Writes figures, results.json and README.md into docs/validation/fnpt_standing_wave/.

Usage: /usr/bin/python3 scripts/validate_fnpt_standing_wave.py [--hyflume build/app/hyflume]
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
from fnpt_validation import read_csv, run_case  # noqa: E402

from standing_wave_theory import StandingWaveExpansion, tadjbakhsh_keller_omega2  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CASE = os.path.join(ROOT, "cases", "fnpt_standing_wave.prm")
OUT = os.path.join(ROOT, "docs", "validation", "fnpt_standing_wave")
G, L, H = 9.81, 1.0, 1.0
K = math.pi / L
KH = K * H
OMEGA_LIN = math.sqrt(G * K * math.tanh(KH))
T_LIN = 2 * math.pi / OMEGA_LIN


def run(hyflume, out, sets):
    js, probes = run_case(hyflume, CASE, out, sets)
    return js, probes, read_csv(os.path.join(out, "steps.csv"))


def period_from_upcrossings(t, y):
    """Mean period from the up-crossings of y - mean(y), each located by the cubic through the
    four samples around it (error O(dt^4))."""
    y = y - np.mean(y)
    times = []
    for i in range(1, len(y) - 2):
        if y[i] < 0 <= y[i + 1]:
            ts, ys = t[i - 1:i + 3], y[i - 1:i + 3]
            c = np.polyfit(ts - t[i], ys, 3)
            roots = [r.real for r in np.roots(c) if abs(r.imag) < 1e-12 and 0 <= r.real <= t[i + 1] - t[i] + 1e-12]
            if roots:
                times.append(t[i] + roots[0])
    times = np.array(times)
    return (times[-1] - times[0]) / (len(times) - 1), times


def elevation_formula(eps):
    """eta(x, 0) of the expansion at steepness eps = kA (dimensional, k = pi/L)."""
    s = StandingWaveExpansion(KH, order=5)
    coef = s.initial_elevation_coefficients(eps)
    terms = [f"{c / K:.15e}*cos({m}*pi*x/L)" for m, c in coef.items() if m > 0 and abs(c) > 1e-16]
    return s, "+".join(terms).replace("+-", "-")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--hyflume", default=os.path.join(ROOT, "build", "app", "hyflume"))
    ap.add_argument("--work", default=os.path.join(ROOT, "runs", "validate_fnpt_standing_wave"))
    args = ap.parse_args()
    os.makedirs(OUT, exist_ok=True)
    results = {"reference": {"omega_linear": OMEGA_LIN, "period_linear": T_LIN, "kh": KH}}

    # 1. Linear run: the case as bundled (A = 1 mm).
    lin_json, lin_p, lin_s = run(args.hyflume, os.path.join(args.work, "linear"), [])
    T_h, crossings = period_from_upcrossings(lin_p["t"], lin_p["left_wall"])
    results["linear"] = {
        "kA": K * 0.001,
        "period": T_h,
        "period_error_relative": T_h / T_LIN - 1,
        "periods_measured": len(crossings) - 1,
    }

    # 2. Nonlinear run at kA = 0.15 from the fifth-order initial surface (phi~ = 0: at rest).
    eps = 0.15
    theory, formula = elevation_formula(eps)
    nl_json, nl_p, nl_s = run(args.hyflume, os.path.join(args.work, "kA0.15"),
                              [f"FNPT/Initial condition/Elevation={formula}", "Case/Name=fnpt_standing_wave_kA0.15"])
    T_nl, _ = period_from_upcrossings(nl_p["t"], nl_p["left_wall"])
    shift = T_h / T_nl - 1  # omega/omega_0 - 1 with omega_0 the small-amplitude discrete frequency
    # The small-amplitude run itself carries the shift (kA)^2 omega2 at kA = 0.00314 (1e-6): remove it.
    eps_lin = K * 0.001
    shift_lin_run = tadjbakhsh_keller_omega2(KH) * eps_lin ** 2
    shift = (1 + shift) * (1 + shift_lin_run) - 1
    tk = tadjbakhsh_keller_omega2(KH) * eps ** 2
    fifth = theory.frequency_ratio(eps) - 1
    results["nonlinear"] = {
        "kA": eps,
        "initial_elevation": formula,
        "period": T_nl,
        "frequency_shift": shift,
        "tadjbakhsh_keller_shift": tk,
        "fifth_order_shift": fifth,
        "error_relative_to_tadjbakhsh_keller": shift / tk - 1,
        "error_relative_to_fifth_order": shift / fifth - 1,
        "expansion_omega2_over_omega0": theory.omega[2] / theory.omega0,
        "formula_omega2": tadjbakhsh_keller_omega2(KH),
    }

    # 3. Conservation in both runs.
    for key, js, st in (("linear", lin_json, lin_s), ("nonlinear", nl_json, nl_s)):
        e = st["kinetic_energy"] + st["potential_energy"]
        vol = st["volume"]
        results[key]["volume_drift_relative"] = float(np.max(np.abs(vol - vol[0])) / js["conservation"]["still_water_volume"])
        results[key]["energy_drift_max_relative"] = float(np.max(np.abs(e / e[0] - 1)))
        results[key]["energy_drift_end_relative"] = float(e[-1] / e[0] - 1)
        results[key]["simulated_periods"] = float(st["t"][-1] / T_LIN)
        results[key]["wall_seconds"] = js["wall_seconds"]
        results[key]["status"] = js["status"]

    checks = {
        "linear period within 0.1 %": abs(results["linear"]["period_error_relative"]) < 1e-3,
        "nonlinear shift within 2 % of Tadjbakhsh & Keller": abs(results["nonlinear"]["error_relative_to_tadjbakhsh_keller"]) < 0.02,
        "volume to 1e-10 (both runs)": max(results["linear"]["volume_drift_relative"], results["nonlinear"]["volume_drift_relative"]) < 1e-10,
        "energy drift below 0.1 % over 20 periods (both runs)": max(results["linear"]["energy_drift_max_relative"], results["nonlinear"]["energy_drift_max_relative"]) < 1e-3,
    }
    checks = {k: bool(v) for k, v in checks.items()}
    results["checks"] = checks
    with open(os.path.join(OUT, "results.json"), "w") as f:
        json.dump(results, f, indent=2)

    # Figures.
    fig, ax = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    t = lin_p["t"] / T_LIN
    ax[0].plot(t, lin_p["left_wall"] * 1e3, "b-", lw=1, label="FNPT, kA = 0.003")
    ax[0].plot(t, 1e3 * 0.001 * np.cos(OMEGA_LIN * lin_p["t"]), "k--", lw=0.8, label="linear theory")
    ax[0].set_ylabel("eta(0, t) [mm]")
    ax[0].legend(loc="upper right")
    ax[0].set_title(f"Standing wave, kh = pi: T_h/T - 1 = {results['linear']['period_error_relative']:.2e}")
    tn = nl_p["t"] / T_LIN
    ax[1].plot(tn, nl_p["left_wall"] * 1e3, "r-", lw=1, label="FNPT, kA = 0.15")
    ax[1].plot(tn, 1e3 * (eps / K) * np.cos(OMEGA_LIN * nl_p["t"]), "k--", lw=0.8, label="linear frequency")
    ax[1].set_xlabel("t / T_linear")
    ax[1].set_ylabel("eta(0, t) [mm]")
    ax[1].legend(loc="upper right")
    ax[1].set_title(f"kA = 0.15: shift {shift:.4e} (T&K {tk:.4e}, 5th order {fifth:.4e})")
    fig.tight_layout()
    fig.savefig(os.path.join(OUT, "elevation_at_wall.png"), dpi=120)

    fig, ax = plt.subplots(1, 2, figsize=(10, 3.6))
    for st, js, lab, c in ((lin_s, lin_json, "kA = 0.003", "b"), (nl_s, nl_json, "kA = 0.15", "r")):
        e = st["kinetic_energy"] + st["potential_energy"]
        ax[0].plot(st["t"] / T_LIN, e / e[0] - 1, c, lw=1, label=lab)
        ax[1].semilogy(st["t"] / T_LIN, np.abs(st["volume"] - st["volume"][0]) / js["conservation"]["still_water_volume"] + 1e-22, c, lw=1, label=lab)
    ax[0].set_xlabel("t / T")
    ax[0].set_ylabel("E(t)/E(0) - 1")
    ax[0].legend()
    ax[1].set_xlabel("t / T")
    ax[1].set_ylabel("|V(t) - V(0)| / V_still")
    ax[1].legend()
    fig.tight_layout()
    fig.savefig(os.path.join(OUT, "conservation.png"), dpi=120)

    kh = np.linspace(0.5, 4, 200)
    fig, ax = plt.subplots(figsize=(6, 3.6))
    ax.plot(kh, [tadjbakhsh_keller_omega2(v) for v in kh], "k-", label="(9T^-4 - 12T^-2 - 3 - 2T^2)/64")
    pts = [0.6, 1.0, 1.5, 2.0, math.pi, 4.0]
    ax.plot(pts, [StandingWaveExpansion(v, order=3).omega[2] / math.sqrt(math.tanh(v)) for v in pts], "ro",
            label="Poincare-Lindstedt expansion (this work)")
    ax.plot([KH], [shift / eps ** 2], "bs", label="FNPT at kA = 0.15")
    ax.axhline(0, color="grey", lw=0.5)
    ax.set_ylim(-0.3, 0.6)
    ax.set_xlabel("kh")
    ax.set_ylabel("(omega/omega_0 - 1)/(kA)^2")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(OUT, "frequency_correction.png"), dpi=120)

    lr, nr = results["linear"], results["nonlinear"]
    with open(os.path.join(OUT, "README.md"), "w") as f:
        f.write(f"""# FNPT standing wave (cases/fnpt_standing_wave.prm)

Closed tank L = 1 m, h = 1 m, mode 1 (kh = pi), 16 x 8 Q2 cells (64 surface nodes per wavelength),
RK4 at T/60, 20 periods. Generated by `scripts/validate_fnpt_standing_wave.py`.

| check | FNPT | reference | criterion |
|---|---|---|---|
| period, kA = 0.003 | T_h = {lr['period']:.8f} s, T_h/T - 1 = {lr['period_error_relative']:.2e} | T = {T_LIN:.8f} s (omega^2 = g k tanh kh) | < 1e-3 |
| frequency shift, kA = 0.15 | {nr['frequency_shift']:.5e} | Tadjbakhsh & Keller {nr['tadjbakhsh_keller_shift']:.5e} (5th order: {nr['fifth_order_shift']:.5e}) | within 2 %: {100 * nr['error_relative_to_tadjbakhsh_keller']:+.2f} % ({100 * nr['error_relative_to_fifth_order']:+.2f} % of 5th order) |
| volume, kA = 0.003 / 0.15 | {lr['volume_drift_relative']:.1e} / {nr['volume_drift_relative']:.1e} of the still-water volume | 0 | < 1e-10 |
| energy drift over 20 periods, kA = 0.003 / 0.15 | max {lr['energy_drift_max_relative']:.1e} / {nr['energy_drift_max_relative']:.1e} | 0 | < 1e-3 |

All checks: {'passed' if all(checks.values()) else 'FAILED: ' + ', '.join(k for k, v in checks.items() if not v)}.

The frequency formula of Tadjbakhsh & Keller (1960) in the design notes (marked unverified
there) was re-derived by an independent Poincare-Lindstedt expansion of the free-surface
conditions (`scripts/standing_wave_theory.py`): omega2/omega0 agrees with the formula to
10 digits at kh = 0.5 ... 6 (at kh = pi: {nr['expansion_omega2_over_omega0']:.10f} vs
{nr['formula_omega2']:.10f}), it vanishes at the critical depth kh = 1.058 and tends to the
deep-water -1/8. The nonlinear run starts from the expansion's fifth-order surface at rest, so
that no free second-harmonic mode is excited (its interaction with the fundamental would shift
the frequency at the same order). omega_0 is the small-amplitude run's frequency (the shift is a
ratio of two runs on the same mesh).

Figures: `elevation_at_wall.png`, `conservation.png`, `frequency_correction.png`.
""")
    print(json.dumps(results, indent=2))
    return 0 if all(checks.values()) else 1


if __name__ == "__main__":
    sys.exit(main())
