#!/usr/bin/python3
"""Validation of second-order wave generation (cases/fnpt_second_order.prm; design notes §1.3, T7).

A piston driven at first order also radiates a spurious free second harmonic, which travels at
its own speed (2 omega)^2 = g k2 tanh(k2 d) and beats with the bound (Stokes) second harmonic: the
second-harmonic amplitude is modulated along the flume with the beat length L_b = 2 pi/(2k - k2).
Second-order generation must remove it: the full theory (Schaffer 1996,
waves::second_order_paddle_complex_amplitude, the default) and, for comparison, Madsen's (1971)
long-wave stroke (waves::second_order_paddle_amplitude). Runs the case with Order = 1 and Order = 2
(paddle mapped into the mesh) with either theory and, for reference, Order = 2 with the paddle at
its mean position. At 61 gauges (1-16 m) it takes the complex harmonic
amplitudes B_n(x) (least squares over 10 periods) and measures
  * the modulation of |B_2| along the flume, M = (max - min)/(max + min) over x >= 5 d (this is the
    ratio free/bound for a two-wave beat), criterion (issue 4): M < 5 % with second-order generation;
  * the free and bound parts by least squares B_2(x) = A_b e^{-2 i k x} + A_f e^{-i k2 x}, and A_b
    against the Stokes second-order bound amplitude a2 = k a1^2 cosh kh (2 + cosh 2kh)/(4 sinh^3 kh)
    (Dean & Dalrymple 1984 §11) for the measured first harmonic a1.
Writes figures, results.json and README.md into docs/validation/fnpt_second_order/.

Usage: /usr/bin/python3 scripts/validate_fnpt_second_order.py [--hyflume build/app/hyflume] [--reuse]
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
from fnpt_validation import run_case, wavenumber  # noqa: E402


ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CASE = os.path.join(ROOT, "cases", "fnpt_second_order.prm")
OUT = os.path.join(ROOT, "docs", "validation", "fnpt_second_order")
G, D, H, T = 9.81, 0.4, 0.04, 2.0
OMEGA = 2 * math.pi / T
T0, T1 = 30.0, 50.0


K1, K2 = wavenumber(OMEGA, D), wavenumber(2 * OMEGA, D)
LB = 2 * math.pi / abs(2 * K1 - K2)


def gauge_positions():
    with open(CASE) as f:
        for line in f:
            if line.strip().startswith("set Gauges"):
                items = line.split("=", 1)[1].split(";")
                return {a.split(":")[0].strip(): float(a.split(":")[1]) for a in items}
    raise RuntimeError("no gauges in the case")


REUSE = False  # --reuse: analyse runs already in --work


def run(hyflume, out, sets):
    return run_case(hyflume, CASE, out, sets, REUSE)


def harmonics(t, y, period=T):
    """Complex amplitudes B_n (n = 1..3), eta ~ Re(B_n e^{i n omega t}), over whole periods."""
    omega = 2 * math.pi / period
    m = (t >= T0) & (t <= T0 + int((T1 - T0) / period) * period + 1e-9)
    tt, yy = t[m], y[m]
    cols = [np.ones_like(tt)]
    for j in (1, 2, 3):
        cols += [np.cos(j * omega * tt), np.sin(j * omega * tt)]
    c = np.linalg.lstsq(np.vstack(cols).T, yy, rcond=None)[0]
    return [c[2 * n - 1] - 1j * c[2 * n] for n in (1, 2, 3)]


def analyse(p, gauges, period=T):
    omega = 2 * math.pi / period
    k1, k2 = wavenumber(omega, D), wavenumber(2 * omega, D)
    xs = np.array(list(gauges.values()))
    B = np.array([harmonics(p["t"], p[n], period) for n in gauges])
    use = xs >= 5 * D
    a2 = np.abs(B[use, 1])
    modulation = (a2.max() - a2.min()) / (a2.max() + a2.min())
    # Numerical first-harmonic wavenumber from the phase of B_1 (uses the model's own dispersion).
    ph = np.unwrap(np.angle(B[use, 0]))
    k_num = -np.polyfit(xs[use], ph, 1)[0]
    M = np.vstack([np.exp(-2j * k_num * xs[use]), np.exp(-1j * k2 * xs[use])]).T
    Ab, Af = np.linalg.lstsq(M, B[use, 1], rcond=None)[0]
    a1 = float(np.mean(np.abs(B[use, 0])))
    kh = k1 * D
    a2_stokes = k1 * a1 ** 2 * math.cosh(kh) * (2 + math.cosh(2 * kh)) / (4 * math.sinh(kh) ** 3)
    return {"x": xs.tolist(), "a1": np.abs(B[:, 0]).tolist(), "a2": np.abs(B[:, 1]).tolist(), "a3": np.abs(B[:, 2]).tolist(),
            "modulation": float(modulation), "bound_fit": float(abs(Ab)), "free_fit": float(abs(Af)),
            "free_over_bound": float(abs(Af) / abs(Ab)), "a1_mean": a1, "k1_numerical": float(k_num),
            "a2_stokes": a2_stokes, "bound_over_stokes": float(abs(Ab) / a2_stokes), "H1": 2 * a1,
            "period": period, "kh": kh, "beat_length": 2 * math.pi / abs(2 * k1 - k2)}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--hyflume", default=os.path.join(ROOT, "build", "app", "hyflume"))
    ap.add_argument("--work", default=os.path.join(ROOT, "runs", "validate_fnpt_second_order"))
    ap.add_argument("--reuse", action="store_true", help="analyse the runs already in --work")
    args = ap.parse_args()
    global REUSE
    REUSE = args.reuse
    os.makedirs(OUT, exist_ok=True)
    gauges = gauge_positions()
    res = {"reference": {"k": K1, "kh": K1 * D, "k2_free": K2, "beat_length": LB, "wavelength": 2 * math.pi / K1,
                         "window": [T0, T1]}}
    # The case (T = 2 s, kh = 0.68) with first- and second-order generation, the mean-position
    # paddle for comparison, and a longer-period wave (T = 2.5 s, kh = 0.53, H = 0.03 m, same
    # Ursell number ~10) where Madsen's long-wave stroke should be closer to exact; its beat length
    # (15 m) is about the gauge array, so there the least-squares split is the measure.
    shallow = ["Wavemaker/Wave period=2.5", "Wavemaker/Wave height=0.03", "Geometry/Length=30",
               "Absorption/Damping zone/Length=10"]
    long_wave = ["Wavemaker/Second-order theory=long-wave"]
    variants = {"order1": (["Wavemaker/Order=1"], T), "order2": ([], T), "order2_long_wave": (long_wave, T),
                "order2_mean_position": (["Wavemaker/Geometry=mean_position"], T),
                "T2.5_order1": (shallow + ["Wavemaker/Order=1"], 2.5), "T2.5_order2": (shallow, 2.5),
                "T2.5_order2_long_wave": (shallow + long_wave, 2.5)}
    for name, (sets, period) in variants.items():
        js, p = run(args.hyflume, os.path.join(args.work, name), sets + [f"Case/Name=fnpt_second_order_{name}"])
        res[name] = analyse(p, gauges, period) | {"status": js["status"], "wall_seconds": js["wall_seconds"],
                                                   "paddle_x2": float(abs(harmonics(p["t"], p["paddle_x"], period)[1]))}
    checks = {"second-order generation: modulation of the second harmonic below 5 % of the bound harmonic":
              res["order2"]["modulation"] < 0.05,
              "second-order generation: free/bound below 5 % (least-squares split)": res["order2"]["free_over_bound"] < 0.05,
              "first-order generation shows the free second harmonic (modulation above 5 %)": res["order1"]["modulation"] > 0.05}
    res["checks"] = {k: bool(v) for k, v in checks.items()}
    with open(os.path.join(OUT, "results.json"), "w") as f:
        json.dump(res, f, indent=2)

    fig, ax = plt.subplots(2, 1, figsize=(9, 6.5), sharex=True)
    for name, st, lab in (("order1", "b-", "first-order generation"), ("order2", "r-", "second order (full theory), paddle in the mesh"),
                          ("order2_long_wave", "m-.", "second order (Madsen long-wave), paddle in the mesh"),
                          ("order2_mean_position", "g--", "second order (full), paddle at mean position")):
        r = res[name]
        ax[0].plot(r["x"], np.array(r["a1"]) / (H / 2), st, lw=1, label=lab)
        ax[1].plot(r["x"], np.array(r["a2"]) / (H / 2), st, lw=1, label=f"{lab}: M = {100 * r['modulation']:.1f} %")
    ax[1].axhline(res["order2"]["a2_stokes"] / (H / 2), color="k", ls=":", label="Stokes bound a2 for the measured a1")
    ax[0].set_ylabel("a1 / (H/2)")
    ax[1].set_ylabel("a2 / (H/2)")
    ax[1].set_xlabel("x [m]")
    ax[0].legend(fontsize=8)
    ax[1].legend(fontsize=8)
    ax[0].set_title(f"H = {H} m, T = {T} s, d = {D} m (kh = {K1 * D:.2f}); beat length {LB:.2f} m", fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(OUT, "harmonics.png"), dpi=120)

    rows = "\n".join(
        f"| {lab} | {100 * res[n]['modulation']:.1f} % | {100 * res[n]['free_over_bound']:.1f} % | {res[n]['bound_fit'] * 1e3:.3f} mm "
        f"({res[n]['bound_over_stokes']:.3f} x Stokes) | {res[n]['H1'] * 1e3:.2f} mm |"
        for n, lab in (("order1", "T = 2 s, first order (moving paddle)"),
                       ("order2", "T = 2 s, second order, full theory (moving paddle), the case"),
                       ("order2_long_wave", "T = 2 s, second order, Madsen long-wave (moving paddle)"),
                       ("order2_mean_position", "T = 2 s, second order full, paddle at its mean position"),
                       ("T2.5_order1", "T = 2.5 s (kh = 0.53, H = 0.03 m), first order"),
                       ("T2.5_order2", "T = 2.5 s, second order, full theory"),
                       ("T2.5_order2_long_wave", "T = 2.5 s, second order, Madsen long-wave")))
    full_over_madsen = res["order2"]["paddle_x2"] / res["order2_long_wave"]["paddle_x2"]
    res["full_over_madsen_paddle_x2"] = full_over_madsen
    with open(os.path.join(OUT, "README.md"), "w") as fo:
        fo.write(f"""# FNPT second-order wave generation (cases/fnpt_second_order.prm)

Piston, H = {H} m, T = {T} s, d = {D} m (kh = {K1 * D:.3f}, wavelength {2 * math.pi / K1:.2f} m); the free second
harmonic has k2 = {K2:.3f} rad/m and beats with the bound one (2k = {2 * K1:.3f} rad/m) over L_b = {LB:.2f} m.
260 x 4 Q2 cells (0.05 m nodes), RK4 at T/50, damping zone from 18 m; 61 gauges 1-16 m, harmonics
over {T0:.0f}-{T1:.0f} s, modulation over x >= 5d. Generated by `scripts/validate_fnpt_second_order.py`.

| generation | modulation M of a2 along the flume | free/bound (least-squares split) | bound a2 | first-harmonic height |
|---|---|---|---|---|
{rows}

Criterion (issue 4): with second-order generation the modulation of the second harmonic is below
5 % of the bound harmonic. All checks: {'passed' if all(checks.values()) else 'FAILED: ' + ', '.join(k for k, v in checks.items() if not v)}.

The second-order stroke of the case is the full theory (Schaffer 1996 superharmonic with the
evanescent modes of both orders, derived in waves/second_order_wavemaker.cc): at kh = {K1 * D:.2f} its
second-harmonic paddle amplitude (measured on the paddle_x probe) is {full_over_madsen:.3f} x Madsen's (1971) long-wave one, which is exact only as kh -> 0. The
measured free/bound ratio falls from {100 * res['order1']['free_over_bound']:.0f} % (first order) to {100 * res['order2_long_wave']['free_over_bound']:.1f} % with Madsen's stroke and to
{100 * res['order2']['free_over_bound']:.1f} % with the full theory; at kh = {res['T2.5_order2']['kh']:.2f}, from {100 * res['T2.5_order1']['free_over_bound']:.0f} % to {100 * res['T2.5_order2_long_wave']['free_over_bound']:.1f} % (Madsen) and
{100 * res['T2.5_order2']['free_over_bound']:.1f} % (full). (Beat length {res['T2.5_order2']['beat_length']:.1f} m at T = 2.5 s, about the length of the gauge array,
so the modulation M of that run covers less than one beat and the least-squares split is the
better measure.) What remains is third-order and numerical: the fully nonlinear tank is an
independent check of the second-order theory, not a reuse of it.
The bound amplitude is compared with Stokes second-order theory for the measured first harmonic.
With the paddle at its mean position the second-order boundary condition lacks the -X phi_xx term
of its Taylor expansion about x = 0, which both theories assume; the fourth row shows its effect.
""")
    print(json.dumps({k: (v if not isinstance(v, dict) else {kk: vv for kk, vv in v.items() if not isinstance(vv, list)})
                      for k, v in res.items()}, indent=2))
    return 0 if all(checks.values()) else 1


if __name__ == "__main__":
    sys.exit(main())
