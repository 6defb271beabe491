#!/usr/bin/python3
"""Validation of the FNPT piston flume (cases/fnpt_flume_regular.prm, the seed thesis's tank).

Runs `hyflume run` twice and checks against independent references:
  1. small stroke (S = 0.01 m, kA = 0.007): the first-harmonic wave height 3h from the paddle
     against the linear piston transfer function H/S = 2 (cosh 2kh - 1)/(sinh 2kh + 2kh)
     (Dean & Dalrymple 1984 §6.2; seed eq. 3.53), within 1 %;
  2. the reflection coefficient of the damping zone by the three-gauge least-squares method of
     Mansard & Funke (1980), below 2 %, at the small and at the full stroke;
  3. the full stroke (S = 0.2 m) as in the seed (§3.15): the gauge at 12 m, eta/S against t omega
     (the seed's Fig. 3.8 axes; the seed gives no digitised data, so the figure shows the linear
     steady amplitude and the linear front arrival x/c_g as the reference), and the first three
     harmonics along the flume.
Writes figures, results.json and README.md into docs/validation/fnpt_flume_regular/.

Usage: /usr/bin/python3 scripts/validate_fnpt_flume_regular.py [--hyflume build/app/hyflume]
"""
import argparse
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from fnpt_validation import harmonics, mansard_funke, run_case, wavenumber  # noqa: E402


ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CASE = os.path.join(ROOT, "cases", "fnpt_flume_regular.prm")
OUT = os.path.join(ROOT, "docs", "validation", "fnpt_flume_regular")
G, D, OMEGA = 9.81, 1.0, 3.13
T = 2 * math.pi / OMEGA
MF_GAUGES = {"mf1": 9.0, "mf2": 9.524, "mf3": 10.4}


K = wavenumber(OMEGA, D)
KH = K * D
H_OVER_S = 2 * (math.cosh(2 * KH) - 1) / (math.sinh(2 * KH) + 2 * KH)
CG = 0.5 * OMEGA / K * (1 + 2 * KH / math.sinh(2 * KH))


REUSE = False  # --reuse: analyse runs already in --work


def run(hyflume, out, sets):
    return run_case(hyflume, CASE, out, sets, REUSE)


def harmonic(t, y, n, t0, t1):
    """Complex amplitude B_n of the n-th harmonic, eta ~ Re(B_n e^{i n omega t}), over the whole
    periods in [t0, t1]."""
    return harmonics(t, y, OMEGA, t0, t1)[n - 1]


def mansard_funke_split(probes, t0, t1):
    """Incident and reflected first-harmonic amplitudes at the three-gauge array (Mansard & Funke 1980)."""
    B = [harmonic(probes["t"], probes[n], 1, t0, t1) for n in MF_GAUGES]
    return mansard_funke(B, list(MF_GAUGES.values()), K)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--hyflume", default=os.path.join(ROOT, "build", "app", "hyflume"))
    ap.add_argument("--work", default=os.path.join(ROOT, "runs", "validate_fnpt_flume_regular"))
    ap.add_argument("--reuse", action="store_true", help="analyse the runs already in --work")
    args = ap.parse_args()
    global REUSE
    REUSE = args.reuse
    os.makedirs(OUT, exist_ok=True)
    # Analysis window: after the ramp, the front and the zone's first reflection have passed the
    # gauges (t > 30 s = 15 T), to the end (60 s).
    t0, t1 = 30.0, 60.0
    res = {"reference": {"k": K, "kh": KH, "wavelength": 2 * math.pi / K, "H_over_S_linear": H_OVER_S,
                         "group_velocity": CG, "period": T}}

    small_stroke = 0.01
    js, ps = run(args.hyflume, os.path.join(args.work, "small_stroke"),
                 [f"Wavemaker/Stroke={small_stroke}", "Time/Snapshot interval=0", "Case/Name=fnpt_flume_small_stroke"])
    H3 = 2 * abs(harmonic(ps["t"], ps["x3h"], 1, t0, t1))
    zi, zr = mansard_funke_split(ps, t0, t1)
    res["small_stroke"] = {"stroke": small_stroke, "H_3h": H3, "H_over_S_3h": H3 / small_stroke,
                           "error_relative": H3 / small_stroke / H_OVER_S - 1,
                           "incident_height_mf": 2 * zi, "reflection_coefficient": zr / zi,
                           "wall_seconds": js["wall_seconds"], "status": js["status"]}

    jf, pf = run(args.hyflume, os.path.join(args.work, "full_stroke"), ["Time/Snapshot interval=2"])
    S = 0.2
    zi_f, zr_f = mansard_funke_split(pf, t0, t1)
    gauges = {"x3h": 3.0, "mf1": 9.0, "mf2": 9.524, "mf3": 10.4, "x12": 12.0, "zone_mid": 24.0}
    harm = {n: [abs(harmonic(pf["t"], pf[n], j, t0, t1)) for j in (1, 2, 3)] for n in gauges}
    res["full_stroke"] = {"stroke": S, "status": jf["status"], "message": jf["message"],
                          "H1_12m": 2 * harm["x12"][0], "H1_over_S_12m": 2 * harm["x12"][0] / S,
                          "H1_over_S_3h": 2 * harm["x3h"][0] / S,
                          "harmonic_amplitudes": {n: {"x": gauges[n], "a1": v[0], "a2": v[1], "a3": v[2]} for n, v in harm.items()},
                          "reflection_coefficient": zr_f / zi_f, "incident_height_mf": 2 * zi_f,
                          "max_crest_ratio": jf["monitor"]["max_crest_ratio"], "max_slope": jf["monitor"]["max_slope"],
                          "wall_seconds": jf["wall_seconds"],
                          "wall_seconds_per_period": jf["wall_seconds_per_reference_period"]}
    # The same full stroke with the paddle's motion mapped into the mesh (Wavemaker/Geometry =
    # moving): the O(S/lambda) error of the mean-position condition goes away.
    jm, pmv = run(args.hyflume, os.path.join(args.work, "full_stroke_moving"),
                  ["Time/Snapshot interval=0", "Wavemaker/Geometry=moving", "Case/Name=fnpt_flume_moving"])
    res["full_stroke_moving_paddle"] = {"status": jm["status"],
                                        "H1_over_S_12m": 2 * abs(harmonic(pmv["t"], pmv["x12"], 1, t0, t1)) / S,
                                        "H1_over_S_3h": 2 * abs(harmonic(pmv["t"], pmv["x3h"], 1, t0, t1)) / S,
                                        "a2_12m": abs(harmonic(pmv["t"], pmv["x12"], 2, t0, t1))}
    checks = {
        "H at 3h within 1 % of the linear transfer function (S = 0.01 m)": abs(res["small_stroke"]["error_relative"]) < 0.01,
        "damping-zone reflection below 2 % (S = 0.01 m)": res["small_stroke"]["reflection_coefficient"] < 0.02,
        "damping-zone reflection below 2 % (S = 0.2 m)": res["full_stroke"]["reflection_coefficient"] < 0.02,
        "full-stroke run completes": jf["status"] == "ok",
    }
    res["checks"] = {k: bool(v) for k, v in checks.items()}
    with open(os.path.join(OUT, "results.json"), "w") as f:
        json.dump(res, f, indent=2)

    # Figures.
    fig, ax = plt.subplots(2, 1, figsize=(9, 6))
    ax[0].plot(ps["t"] / T, ps["x3h"] / small_stroke, "b-", lw=0.8, label="FNPT, x = 3h")
    for s in (1, -1):
        ax[0].axhline(s * H_OVER_S / 2, color="k", ls="--", lw=0.8, label="linear transfer function, H/2S" if s == 1 else None)
    ax[0].axvspan(t0 / T, t1 / T, color="0.9", zorder=0)
    ax[0].set_xlabel("t / T")
    ax[0].set_ylabel("eta / S")
    ax[0].set_title(f"S = 0.01 m: H/S at 3h = {H3 / small_stroke:.4f} vs {H_OVER_S:.4f} ({100 * res['small_stroke']['error_relative']:+.2f} %), "
                    f"K_r = {100 * res['small_stroke']['reflection_coefficient']:.2f} %", fontsize=9)
    ax[0].legend(loc="lower right", fontsize=8)
    tw = pf["t"] * OMEGA
    ax[1].plot(tw, pf["x12"] / S, "r-", lw=0.8, label="FNPT, x = 12 m, S = 0.2 m")
    for s in (1, -1):
        ax[1].axhline(s * H_OVER_S / 2, color="k", ls="--", lw=0.8, label="linear steady amplitude" if s == 1 else None)
    ax[1].axvline(12.0 / CG * OMEGA, color="g", ls=":", label="linear front arrival 12 m / c_g")
    ax[1].set_xlabel("t omega")
    ax[1].set_ylabel("eta / S")
    ax[1].set_title(f"Seed tank (§3.15) at the full stroke: H1/S at 12 m = {res['full_stroke']['H1_over_S_12m']:.3f}, "
                    f"K_r = {100 * res['full_stroke']['reflection_coefficient']:.2f} %", fontsize=9)
    ax[1].legend(loc="lower right", fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(OUT, "gauges.png"), dpi=120)

    fig, ax = plt.subplots(figsize=(7, 3.6))
    xs = [gauges[n] for n in gauges]
    for j, mk in zip(range(3), "osd"):
        ax.plot(xs, [harm[n][j] / (S / 2) for n in gauges], mk + "-", label=f"harmonic {j + 1}")
    ax.axvspan(19.5, 30, color="0.9", label="damping zone")
    ax.set_yscale("log")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("a_n / (S/2)")
    ax.legend(fontsize=8)
    ax.set_title("Full stroke: harmonic amplitudes along the flume", fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(OUT, "harmonics.png"), dpi=120)

    s, f = res["small_stroke"], res["full_stroke"]
    with open(os.path.join(OUT, "README.md"), "w") as fo:
        fo.write(f"""# FNPT regular-wave flume (cases/fnpt_flume_regular.prm)

The seed thesis's tank (§3.14-3.15): depth 1 m, piston X = (S/2) sin(3.13 t), T = {T:.4f} s,
kh = {KH:.4f}, wavelength {2 * math.pi / K:.3f} m; 30 m flume with a 10.5 m damping zone (two
wavelengths); 120 x 6 Q2 cells, RK4 at T/50, LH&C filter every 10 steps; 30 periods.
Generated by `scripts/validate_fnpt_flume_regular.py`; analysis window {t0:.0f}-{t1:.0f} s.

| check | FNPT | reference | criterion |
|---|---|---|---|
| H/S at 3h, S = 0.01 m | {s['H_over_S_3h']:.4f} ({100 * s['error_relative']:+.2f} %) | {H_OVER_S:.4f} (linear piston transfer function) | within 1 % |
| reflection of the damping zone, S = 0.01 m | K_r = {100 * s['reflection_coefficient']:.2f} % | Mansard & Funke (1980), gauges at 9.0, 9.524, 10.4 m | < 2 % |
| reflection of the damping zone, S = 0.2 m | K_r = {100 * f['reflection_coefficient']:.2f} % | same | < 2 % |
| first-harmonic H/S at 12 m, S = 0.2 m | {f['H1_over_S_12m']:.4f} | linear {H_OVER_S:.4f} (the paddle is at its mean position: O(S/lambda) = 4 %) | plotted |
| the same with the paddle mapped into the mesh (Geometry = moving) | {res['full_stroke_moving_paddle']['H1_over_S_12m']:.4f} | linear {H_OVER_S:.4f} (kA = {K * res['full_stroke_moving_paddle']['H1_over_S_12m'] * S / 2:.2f}: nonlinear) | reported |

All checks: {'passed' if all(checks.values()) else 'FAILED: ' + ', '.join(k for k, v in checks.items() if not v)}.

At the full stroke the wave is moderately nonlinear (kA = {K * f['H1_12m'] / 2:.3f}); the second and third
harmonics along the flume are in `harmonics.png` (the second harmonic beats along the flume because
linear generation also makes a free second harmonic; see fnpt_second_order). The seed gives its
12 m gauge only as a figure (Fig. 3.8, eta/S against t omega); `gauges.png` shows ours on the same
axes with the linear steady amplitude and the linear front arrival. The SPH flume of the
sloshing/wavemaker issue does not exist yet, so there is no SPH curve.
Largest kinematic breaking ratio u/c at the crests: {f['max_crest_ratio']:.2f}; largest slope {f['max_slope']:.2f}.
""")
    print(json.dumps(res, indent=2))
    return 0 if all(checks.values()) else 1


if __name__ == "__main__":
    sys.exit(main())
