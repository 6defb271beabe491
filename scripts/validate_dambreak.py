#!/usr/bin/python3
"""Validation of the standalone delta-SPH solver on dam breaks (issue 2, section 5).

Runs (with the hyflume program of BUILD_DIR):
  * Martin & Moyce (1952) 2:1 column, a/dp = 50 and 100: surge front against the experiment;
  * Zhou et al. (1999) dam break, H/dp = 50 and 100: right-wall pressure P1/P2 against the
    experiment (Buchner 2002) and Marrone et al. (2011) delta-SPH;
  * the Zhou dam break at H/dp = 50 with plain WCSPH (delta = 0): pressure noise against delta-SPH.
and writes the figures and results.json into docs/validation/dambreak/ (its README.md is written
by hand from them).

usage: validate_dambreak.py [--build build] [--work docs/validation/work] [--out docs/validation/dambreak]
                            [--quick] [--ensemble N] [--set ENTRY=VALUE]...
  --set: a case entry added to every run (e.g. "SPH/Time stepping/CFL=0.9"), after the run's own
      (so it overrides them: do not set an entry that the script varies, such as the ensemble's
      sound speed or the WCSPH run's Delta); it needs a --work and an --out of its own.
  --quick: coarser runs (a/dp = 25/50, H/dp = 25/50) to try the pipeline in a few minutes.
  --ensemble N: also run the Zhou dam break N more times at each resolution with c0 changed by
      k parts in 1e9 (k = 1..N), far below anything physical, and report how many runs lived
      through the impact and the spread of the P1 numbers over them (results.json ->
      zhou_ensemble). The impact is chaotic, so one run's numbers are one draw from that spread.
"""
import argparse
import json
import os
import subprocess
import sys
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)
from refdata import case_entry, probe_reading, probes, refdata, run_hyflume, run_info  # noqa: E402

G = 9.81
A_MM = 0.05715  # Martin & Moyce column width [m]
H_ZHOU = 0.6
# The readings of the P1 sensor in cases/dambreak_zhou.prm: the centre point (the issue's
# definition), the 90 mm transducer face centred there, and the lowered numerical sensor of
# Adami et al. (2012).
P1_READINGS = ("P1", "P1_face", "P1_adami")
# The arrival of the stream at the right wall, T = t sqrt(g/H): the experiment's P1 rises through
# 0.3 rho g H at T = 2.573.
ARRIVAL_T = (2.4, 2.7)
# The point probe P1 read as `Probes/Pressure wet fraction` would read it at each of these
# fractions: 0 (dry) where its column P1_wet, the share of the support outside the walls that the
# water fills, is below the fraction. Only the probe differs, not the flow.
WET_FRACTIONS = (0.1, 0.2, 0.3, 0.5)


def first_two(columns):
    """The first two columns of a reference table (their names differ from file to file)."""
    k = list(columns)
    return columns[k[0]], columns[k[1]]


EXTRA_SETS = []  # --set: case entries added to every run


def run(build, case, out, sets, extra=()):
    """Runs a bundled case with --set overrides (and extra arguments such as --threads=2)."""
    cmd = [os.path.join(build, "app", "hyflume"), "run", os.path.join(ROOT, "cases", case), "--out", out]
    for s in list(sets) + EXTRA_SETS:
        cmd += ["--set", s]
    cmd += list(extra)
    t0 = time.time()
    # A run that dies before writing run.json must not leave an earlier run's to be read.
    if os.path.exists(os.path.join(out, "run.json")):
        os.remove(os.path.join(out, "run.json"))
    print("running:", " ".join(cmd), flush=True)
    r = run_hyflume(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    info = run_info(out)
    print(f"  {info['status']} in {time.time() - t0:.0f} s", flush=True)
    if info["status"] != "ok":
        print("  ", info["message"], r.stderr[-500:])
    return info


def impact_time(T, p, threshold=0.3):
    """First rise of p/(rho g H) through the threshold, linearly interpolated."""
    ok = np.isfinite(p)
    T, p = T[ok], p[ok]
    i = int(np.argmax(p > threshold))
    if p[i] <= threshold:
        return float("nan")
    if i == 0:
        return float(T[0])
    return float(T[i - 1] + (threshold - p[i - 1]) * (T[i] - T[i - 1]) / (p[i] - p[i - 1]))


def window_mean(T, p, a, b):
    """Time average over [a, b] of a curve sampled at T (trapezoidal on the samples)."""
    ok = np.isfinite(p)
    grid = np.linspace(a, b, 2001)
    return float(np.mean(np.interp(grid, T[ok], p[ok])))


def sensor_metrics(T, p, exp_impact, exp_mean):
    """Impact time (first rise through 0.3) and mean over 3 <= T <= 5 of p/(rho g H), and their
    errors against the experiment's."""
    r = {"impact_T": impact_time(T, p), "mean_3_5": window_mean(T, p, 3, 5)}
    r["impact_error"] = r["impact_T"] / exp_impact - 1
    r["mean_error"] = r["mean_3_5"] / exp_mean - 1
    return r


def front_errors(T, Z, Te, Ze):
    """Relative error of the surge front Z(T) at the experiment's points Te, Ze with 2 <= T <= 5."""
    sel = (Te >= 2) & (Te <= 5)
    return Te[sel], np.interp(Te[sel], T, Z) / Ze[sel] - 1


def highpass_rms(T, p, a, b, width=0.2):
    """RMS over [a, b] of p minus its moving average over `width` (nondimensional time)."""
    grid = np.arange(a - width, b + width, 0.002)
    q = np.interp(grid, T, p)
    n = int(round(width / 0.002))
    smooth = np.convolve(q, np.ones(n) / n, mode="same")
    s = (grid >= a) & (grid <= b)
    return float(np.sqrt(np.mean((q[s] - smooth[s]) ** 2))), grid, q - smooth


def style_pressure_panel(ax, title, ylabel, ytop):
    """The look shared by the wall-pressure panels against T."""
    ax.set_title(title, fontsize=9)
    ax.set_ylabel(ylabel)
    ax.set_ylim(-0.5, ytop)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="upper left")


def save_time_panels(fig, bottom, xlim, path):
    """Labels the shared T axis on the bottom panel, and writes and closes the figure."""
    bottom.set_xlim(*xlim)
    bottom.set_xlabel(r"$T = t\sqrt{g/H}$")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def spread(metrics):
    """Over several runs' sensor_metrics: how many impact times are within 5 %, how many runs never
    cross the threshold, and the ranges and means of the impact-time and mean errors."""
    errors = [x["impact_error"] for x in metrics if np.isfinite(x["impact_error"])]
    means = [x["mean_error"] for x in metrics if np.isfinite(x["mean_error"])]
    return {"impact_within_5_percent": sum(1 for e in errors if abs(e) <= 0.05),
            "impact_never_crossed": len(metrics) - len(errors),
            "impact_error_range": [min(errors), max(errors)] if errors else None,
            "mean_error_range": [min(means), max(means)] if means else None,
            "impact_error_mean": float(np.mean(errors)) if errors else None,
            "mean_error_mean": float(np.mean(means)) if means else None}


def zhou_ensemble(a, resolutions, zhou, zruns, exp1, exp_impact, exp_mean):
    """The Zhou dam break again with c0 changed by k parts in 1e9, k = 1..a.ensemble, at each
    resolution: which runs live through the impact, and the spread of the P1 readings' numbers
    over the runs (the unperturbed run of `zhou` included as k = 0), with the largest reading at
    the arrival (ARRIVAL_T) that decides whether the impact is caught there. Plots the finest
    resolution's runs around the arrival (zhou_ensemble.png)."""
    factor = float(case_entry("dambreak_zhou.prm", "Sound speed factor"))
    norm = 1000 * G * H_ZHOU
    out_all = {"relative_c0_change_per_k": 1e-9}
    curves = {}
    for n in resolutions:
        curves[n] = {0: zruns[n]}
        runs = [{"k": 0, "status": zhou[str(n)]["status"],
                 "shifting_steps_beyond_limit": zhou[str(n)]["shifting_steps_beyond_limit"],
                 **{probe: dict(zhou[str(n)][probe]) for probe in P1_READINGS}}]
        for k in range(1, a.ensemble + 1):
            out = os.path.join(a.work, f"zhou_{n}_c0_{k}")
            info = run(a.build, "dambreak_zhou.prm", out,
                       [f"SPH/Particle spacing={H_ZHOU / n}", "Time/Snapshot interval=0",
                        f"SPH/Sound speed factor={factor * (1 + k * 1e-9):.12f}"])
            r = {"k": k, "status": info["status"], "message": info.get("message", ""),
                 "simulated_time": info.get("simulated_time"),
                 "shifting_steps_beyond_limit": info.get("shifting_steps_beyond_limit")}
            if info["status"] == "ok":
                d = probes(out)
                T = d["t"] * np.sqrt(G / H_ZHOU)
                for probe in P1_READINGS:
                    r[probe] = sensor_metrics(T, d[probe] / norm, exp_impact, exp_mean)
                curves[n][k] = (T, d)
            runs.append(r)
        for r in runs:
            if r["status"] != "ok":
                continue
            T, d = curves[n][r["k"]]
            sel = (T >= ARRIVAL_T[0]) & (T <= ARRIVAL_T[1])
            for probe in P1_READINGS:
                r[probe]["arrival_max"] = float(np.nanmax(d[probe][sel] / norm))
            r["P1_wet_threshold"] = {str(f): sensor_metrics(T, probe_reading(d, "P1", wet_fraction=f) / norm,
                                                            exp_impact, exp_mean)
                                     for f in WET_FRACTIONS}
            # as `Probes/Pressure reading = membrane` reads it (the dry part of the support at 0)
            r["P1_membrane"] = sensor_metrics(T, probe_reading(d, "P1", "membrane") / norm, exp_impact, exp_mean)
        lived = [r for r in runs if r["status"] == "ok"]
        summary = {"runs": runs, "ran_through": len(lived), "of": len(runs), "arrival_window_T": list(ARRIVAL_T)}
        for probe in P1_READINGS:
            summary.update({f"{probe}_{key}": v for key, v in spread([r[probe] for r in lived]).items()})
            v = [r[probe]["arrival_max"] for r in lived]
            summary[f"{probe}_arrival_max_range"] = [min(v), max(v)] if v else None
        for f in WET_FRACTIONS:
            summary[f"P1_wet_{f}"] = spread([r["P1_wet_threshold"][str(f)] for r in lived])
        summary["P1_membrane"] = spread([r["P1_membrane"] for r in lived])
        out_all[str(n)] = summary
    n = resolutions[-1]
    fig, axes = plt.subplots(2, 1, figsize=(9, 7), sharex=True)
    for ax, name, title in ((axes[0], "P1", "P1 at the sensor centre (0.160 m), the issue's reading"),
                            (axes[1], "P1_adami", "P1 on the lowered sensor of Adami et al. 2012")):
        k = list(exp1)
        ax.plot(exp1[k[0]], exp1[k[1]], "k.", ms=4, label="experiment (Buchner 2002)")
        for i, (T, d) in enumerate(curves[n][r["k"]] for r in out_all[str(n)]["runs"]
                                   if r["status"] == "ok"):
            ax.plot(T, d[name] / norm, lw=0.6, alpha=0.8,
                    label=f"hyflume, H/dp = {n}, {len(curves[n])} runs, c0 changed by 0-{a.ensemble} parts in 1e9"
                    if i == 0 else None)
        ax.axhline(0.3, color="tab:red", lw=0.8, ls="--", label=r"impact threshold 0.3 $\rho g H$")
        ax.axvline(exp_impact, color="k", lw=0.6, ls=":")
        style_pressure_panel(ax, title, r"$p/(\rho g H)$", 2.6 if name == "P1" else 1.6)
    save_time_panels(fig, axes[1], (2.3, 5.2), os.path.join(a.out, "zhou_ensemble.png"))
    return out_all


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--work", default=os.path.join(ROOT, "docs", "validation", "work"))
    ap.add_argument("--out", default=os.path.join(ROOT, "docs", "validation", "dambreak"))
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--ensemble", type=int, default=0, metavar="N")
    ap.add_argument("--set", action="append", default=[], metavar="ENTRY=VALUE",
                    help="a case entry for every run")
    a = ap.parse_args()
    if a.set and (os.path.abspath(a.out) == os.path.join(ROOT, "docs", "validation", "dambreak")
                  or os.path.abspath(a.work) == os.path.join(ROOT, "docs", "validation", "work")):
        print("validate_dambreak.py: --set needs a --work and an --out of its own (not the defaults)", file=sys.stderr)
        sys.exit(2)
    EXTRA_SETS.extend(a.set)
    os.makedirs(a.work, exist_ok=True)
    os.makedirs(a.out, exist_ok=True)
    res_mm = (25, 50) if a.quick else (50, 100)
    res_zh = (25, 50) if a.quick else (50, 100)
    results = {"martin_moyce": {}, "zhou": {}, "noise": {}}

    # --- Martin & Moyce surge front ------------------------------------------------------------
    mm_exp = refdata("martin_moyce_1952_surge_front_a2.25in_pysph.csv")
    mm_exp2 = refdata("martin_moyce_1952_surge_front_a1.125in_pysph.csv")
    ko = refdata("koshizuka_oka_1996_surge_front_pysph.csv")
    Te, Ze = first_two(mm_exp)
    fronts = {}
    for n in res_mm:
        out = os.path.join(a.work, f"mm_{n}")
        info = run(a.build, "dambreak_martin_moyce.prm", out,
                   [f"SPH/Particle spacing={A_MM / n}", "Time/Snapshot interval=0"])
        d = probes(out)
        T = d["t"] * np.sqrt(2 * G / A_MM)
        Z = d["front"] / A_MM
        fronts[n] = (T, Z)
        Tsel, err = front_errors(T, Z, Te, Ze)
        results["martin_moyce"][str(n)] = {
            "status": info["status"], "wall_seconds": info.get("wall_seconds"),
            "fluid_particles": info["particles"]["fluid"],
            "front_error_max": float(np.max(np.abs(err))), "front_error_mean": float(np.mean(err)),
            "front_error_points": [[float(t), float(e)] for t, e in zip(Tsel, err)],
        }
    grid = np.linspace(2, 5, 301)
    z0 = np.interp(grid, *fronts[res_mm[0]])
    z1 = np.interp(grid, *fronts[res_mm[1]])
    results["martin_moyce"]["resolutions_max_difference"] = float(np.max(np.abs(z0 / z1 - 1)))
    fig, ax = plt.subplots(figsize=(7, 5))
    ax.plot(Te, Ze, "ks", mfc="none", label="Martin & Moyce 1952, a = 2.25 in")
    ax.plot(*first_two(mm_exp2), "k^", mfc="none", label="Martin & Moyce 1952, a = 1.125 in")
    ax.plot(*first_two(ko), "ko", mfc="none", label="Koshizuka & Oka 1996")
    for n in res_mm:
        ax.plot(*fronts[n], label=f"hyflume a/dp = {n}")
    ax.axvspan(2, 5, color="0.9", zorder=-1)
    ax.set_xlim(0, 6)
    ax.set_ylim(1, 9)
    ax.set_xlabel(r"$T = t\sqrt{2g/a}$")
    ax.set_ylabel(r"$Z = x_{front}/a$")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "martin_moyce_front.png"), dpi=120)
    plt.close(fig)

    # --- Zhou dam break pressures ----------------------------------------------------------------
    exp1 = refdata("dambreak_zhou_buchner_pressure_P1_exp.csv")
    exp2 = refdata("dambreak_zhou_buchner_pressure_P2_exp.csv")
    mar1 = refdata("dambreak_marrone2011_pressure_P1_deltaSPH.csv")
    mar2 = refdata("dambreak_marrone2011_pressure_P2_deltaSPH.csv")
    Tx1, Px1 = exp1["T_t_sqrt_g_over_H"], exp1["p1_over_rho_g_H"]
    exp_impact = impact_time(Tx1, Px1)
    exp_mean = window_mean(Tx1, Px1, 3, 5)
    results["zhou"]["experiment"] = {"impact_T": exp_impact, "mean_P1_3_5": exp_mean}
    mar_ok = np.isfinite(mar1["h320"])
    results["zhou"]["marrone_h320"] = {
        "impact_T": impact_time(mar1["T_t_sqrt_g_over_H"], mar1["h320"]),
        "mean_P1_3_5": window_mean(mar1["T_t_sqrt_g_over_H"][mar_ok], mar1["h320"][mar_ok], 3, 5)}
    zruns = {}
    norm = 1000 * G * H_ZHOU
    # The case file's probes plus points up the right wall, for the mean pressure profile over the
    # window (where along the wall the simulated pressure takes the experiment's mean).
    case_probes = case_entry("dambreak_zhou.prm", "Pressure")
    profile_z = [0.01, 0.02, 0.04, 0.06, 0.08, 0.10, 0.12, 0.14, 0.16, 0.18, 0.20, 0.24, 0.28, 0.32]
    probe_set = "Probes/Pressure=" + case_probes + "".join(
        f"; wall_{1000 * z:.0f}mm: 3.22, {z}" for z in profile_z)
    for n in res_zh:
        out = os.path.join(a.work, f"zhou_{n}")
        info = run(a.build, "dambreak_zhou.prm", out,
                   [f"SPH/Particle spacing={H_ZHOU / n}", "Time/Snapshot interval=0", probe_set])
        d = probes(out)
        T = d["t"] * np.sqrt(G / H_ZHOU)
        zruns[n] = (T, d)
        r = {"status": info["status"], "wall_seconds": info.get("wall_seconds"),
             "fluid_particles": info["particles"]["fluid"], "steps": info.get("steps"),
             "shifting_steps_beyond_limit": info.get("shifting_steps_beyond_limit"),
             "spilled_particles": info.get("spilled_particles"), "spilled_mass": info.get("spilled_mass")}
        r["wall_profile_mean_3_5"] = [[z, window_mean(T, d[f"wall_{1000 * z:.0f}mm"] / norm, 3, 5)]
                                      for z in profile_z]
        # how much of each point's support the water fills, on average over the window
        r["wall_profile_wet_3_5"] = [[z, window_mean(T, d[f"wall_{1000 * z:.0f}mm_wet"], 3, 5)]
                                     for z in profile_z]
        r["P1_wet_mean_2_6_to_3_2"] = window_mean(T, d["P1_wet"], 2.6, 3.2)
        for probe in P1_READINGS:
            r[probe] = sensor_metrics(T, d[probe] / norm, exp_impact, exp_mean)
        # The same flow read with `Probes/Pressure reading = membrane` (the dry part of a support
        # reads 0): for the sensor faces the run itself must read so, point by point.
        out_m = os.path.join(a.work, f"zhou_{n}_membrane")
        info_m = run(a.build, "dambreak_zhou.prm", out_m,
                     [f"SPH/Particle spacing={H_ZHOU / n}", "Time/Snapshot interval=0", "Probes/Pressure reading=membrane"])
        if info_m["status"] != "ok":
            raise SystemExit(f"{out_m}: the membrane run failed ({info_m['message']}); its flow is that of {out}")
        dm = probes(out_m)
        r["membrane"] = {probe: sensor_metrics(dm["t"] * np.sqrt(G / H_ZHOU), dm[probe] / norm, exp_impact, exp_mean)
                         for probe in P1_READINGS}
        results["zhou"][str(n)] = r
    fig, axes = plt.subplots(3, 1, figsize=(9, 10.5), sharex=True)
    panels = ((axes[0], "P1", "P1 (point at the sensor centre, 0.160 m)", exp1, mar1),
              (axes[1], "P1_adami", "P1 on the numerical sensor of Adami et al. 2012 (0.070-0.160 m)", exp1, mar1),
              (axes[2], "P2", "P2 (point at the sensor centre, 0.584 m)", exp2, mar2))
    for ax, name, title, ex, mar in panels:
        k = list(ex)
        ax.plot(ex[k[0]], ex[k[1]], "k.", ms=4, label="experiment (Buchner 2002)")
        ax.plot(mar["T_t_sqrt_g_over_H"], mar["h320"], color="tab:green", lw=1.2,
                label=r"Marrone et al. 2011 $\delta$-SPH, H/dx = 320")
        for n, color in zip(res_zh, ("tab:orange", "tab:blue")):
            T, d = zruns[n]
            ax.plot(T, d[name] / norm, color=color, lw=0.7, label=f"hyflume, H/dp = {n}")
        style_pressure_panel(ax, title, rf"$p_{name[1]}/(\rho g H)$", 0.8 if name == "P2" else 1.6)
    save_time_panels(fig, axes[2], (2, 7.5), os.path.join(a.out, "zhou_pressure.png"))

    # Mean pressure up the right wall over 3 <= T <= 5 against the experiment's and Marrone et al.'s
    # mean at the sensor centre.
    fig, (ax, axw) = plt.subplots(1, 2, figsize=(8.5, 5), sharey=True, gridspec_kw={"width_ratios": [3, 2]})
    for n, color in zip(res_zh, ("tab:orange", "tab:blue")):
        prof = np.array(results["zhou"][str(n)]["wall_profile_mean_3_5"])
        ax.plot(prof[:, 1], prof[:, 0], "o-", color=color, ms=3, label=f"hyflume, H/dp = {n}")
        wet = np.array(results["zhou"][str(n)]["wall_profile_wet_3_5"])
        axw.plot(wet[:, 1], wet[:, 0], "o-", color=color, ms=3, label=f"H/dp = {n}")
        mean_adami = results["zhou"][str(n)]["P1_adami"]["mean_3_5"]
        ax.plot([mean_adami, mean_adami], [0.07, 0.16], "-", color=color, lw=4, alpha=0.4,
                label=f"hyflume on the sensor of Adami et al. 2012, H/dp = {n}")
    ax.errorbar([exp_mean], [0.16], yerr=[[0.045], [0.045]], fmt="ks", capsize=3,
                label="experiment (Buchner 2002), P1 (90 mm face)")
    ax.plot([results["zhou"]["marrone_h320"]["mean_P1_3_5"]], [0.16], "g^",
            label=r"Marrone et al. 2011 $\delta$-SPH, P1 (drawn at 0.16 m)")
    ax.set_xlabel(r"mean $p/(\rho g H)$ over $3 \leq t\sqrt{g/H} \leq 5$")
    ax.set_ylabel("z on the right wall [m]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    axw.axhline(0.16, color="k", lw=0.6, ls=":")
    axw.set_xlim(0, 1.1)
    axw.set_xlabel("mean wetted fraction (1: covered)")
    axw.grid(alpha=0.3)
    axw.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "zhou_wall_profile.png"), dpi=120)
    plt.close(fig)

    if a.ensemble > 0:
        results["zhou_ensemble"] = zhou_ensemble(a, res_zh, results["zhou"], zruns, exp1, exp_impact, exp_mean)

    # --- Pressure noise: delta-SPH against plain WCSPH -------------------------------------------
    n = res_zh[0]
    out = os.path.join(a.work, f"zhou_{n}_wcsph")
    info_w = run(a.build, "dambreak_zhou.prm", out,
                 [f"SPH/Particle spacing={H_ZHOU / n}", "Time/Snapshot interval=0", "SPH/Delta=0"])
    dw = probes(out)
    Tw = dw["t"] * np.sqrt(G / H_ZHOU)
    Td, dd = zruns[n]
    # Plain WCSPH is at the edge of stability here: a run may stop (exit 3, velocity or density
    # blow-up) after the impact. Then compare the two over the part of the window it lived through.
    win = (3.0, 5.0)
    failed_T = None
    if info_w["status"] != "ok":
        failed_T = float(info_w["simulated_time"]) * np.sqrt(G / H_ZHOU)
        win = (2.6, min(5.0, failed_T - 0.1))
    rms_d, gd, hd = highpass_rms(Td, dd["P1"] / norm, *win)
    rms_w, gw, hw = highpass_rms(Tw, dw["P1"] / norm, *win)
    results["noise"] = {"resolution": n, "highpass_window_T": 0.2, "window_T": list(win),
                        "wcsph_status": info_w["status"], "wcsph_message": info_w["message"],
                        "wcsph_failure_T": failed_T,
                        "rms_P1_delta_sph": rms_d, "rms_P1_wcsph": rms_w, "ratio": rms_w / rms_d}
    fig, axes = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    wlabel = r"plain WCSPH ($\delta$ = 0)" + (f", stopped at T = {failed_T:.2f}" if failed_T else "")
    axes[0].plot(Tw, dw["P1"] / norm, color="tab:gray", lw=0.6, label=wlabel)
    axes[0].plot(Td, dd["P1"] / norm, color="tab:blue", lw=0.8, label=r"$\delta$-SPH ($\delta$ = 0.1)")
    axes[0].set_ylim(-1, 2)
    axes[0].set_ylabel(r"$p_1/(\rho g H)$")
    axes[0].legend(fontsize=8)
    axes[1].plot(gw, hw, color="tab:gray", lw=0.6, label=f"WCSPH, RMS {rms_w:.3f}")
    axes[1].plot(gd, hd, color="tab:blue", lw=0.8, label=f"delta-SPH, RMS {rms_d:.3f}")
    axes[1].set_ylabel("P1 minus moving average (0.2)")
    axes[1].set_xlabel(r"$T = t\sqrt{g/H}$")
    axes[1].set_xlim(*win)
    axes[1].set_ylim(-1, 1)
    axes[1].legend(fontsize=8)
    for ax in axes:
        ax.grid(alpha=0.3)
    fig.suptitle(f"Zhou dam break, H/dp = {n}: pressure noise at P1")
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "zhou_pressure_noise.png"), dpi=120)
    plt.close(fig)

    if EXTRA_SETS:
        results["extra_sets"] = EXTRA_SETS
    with open(os.path.join(a.out, "results.json"), "w") as f:
        json.dump(results, f, indent=2)
    print(json.dumps(results, indent=2)[:4000])


if __name__ == "__main__":
    main()
