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

With --time-step, the SPH time step instead of the particle spacing: the acoustic CFL number
(symplectic, 0.3 ... 1.5, and RK4, 0.6 ... 2.4) and the numerical sound speed (5 ... 20 sqrt(g H))
on the Zhou dam break (H/dp = 50 and, for the CFL, 100), the Martin & Moyce column (a/dp = 50) and
the first-mode standing wave (depth/dp = 50: period against linear theory, kinetic-energy decay
against seed eq. 5.11) and the resonant sloshing (CFL 0.6 ... 1.2: the wall elevation against the
FNPT tank); each against its reference and against the run with the smallest step; writes
time_step.png and time_step_results.json (about 12 minutes).

With --fnpt, the FNPT flume instead (cases/fnpt_flume_regular.prm made 12 wavelengths long plus a
two-wavelength damping zone, stroke 0.01 m so that linear theory holds): the first-harmonic wave
height 1 and 9 wavelengths from the paddle against the linear piston transfer function, and the
phase change between the two against linear dispersion, for 8 ... 32 surface nodes per wavelength
and 25 ... 100 steps per period, against the wall seconds per wave period; writes
fnpt_cost_accuracy.png and fnpt_results.json.

usage: cost_accuracy.py [--build build] [--work docs/validation/work/cost] [--threads 2]
                        [--zhou 20,30,50,70,100,140] [--mm 25,50,100] [--fnpt] [--time-step [--plot-only]]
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
from validate_dambreak import (A_MM, G, H_ZHOU, first_two, front_errors, highpass_rms, impact_time, run,  # noqa: E402
                               sensor_metrics, window_mean)
from fnpt_validation import harmonics, wavenumber  # noqa: E402


def ints(text):
    return [int(v) for v in text.split(",") if v.strip()]


def cost_of(info):
    """What a run cost, from its run.json."""
    return {"status": info["status"], "wall_seconds": info["wall_seconds"],
            "wall_seconds_per_simulated_second": info["wall_seconds_per_simulated_second"],
            "fluid_particles": info["particles"].get("fluid"), "steps": info["steps"]}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--work", default=os.path.join(ROOT, "docs", "validation", "work", "cost"))
    ap.add_argument("--out", default=os.path.join(ROOT, "docs", "validation", "cost_accuracy"))
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--zhou", type=ints, default=[20, 30, 50, 70, 100, 140])
    ap.add_argument("--mm", type=ints, default=[25, 50, 100])
    ap.add_argument("--fnpt", action="store_true", help="the FNPT flume instead of the SPH dam breaks")
    ap.add_argument("--time-step", action="store_true",
                    help="the SPH time step (CFL number, sound speed, integrator) instead of the resolution")
    ap.add_argument("--plot-only", action="store_true", help="with --time-step: redraw from time_step_results.json")
    a = ap.parse_args()
    if not a.plot_only:
        os.makedirs(a.work, exist_ok=True)
    os.makedirs(a.out, exist_ok=True)
    if a.fnpt:
        return fnpt_flume(a)
    if a.time_step:
        if a.plot_only:
            with open(os.path.join(a.out, "time_step_results.json")) as f:
                return plot_time_step(a, json.load(f))
        return time_step_study(a)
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
        r = cost_of(info)
        for probe in ("P1", "P1_adami"):
            r[probe] = sensor_metrics(T, d[probe] / norm, exp["impact_T"], exp["mean_3_5"])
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
    mm = {}
    for n in a.mm:
        out = os.path.join(a.work, f"mm_{n}")
        info = run(a.build, "dambreak_martin_moyce.prm", out,
                   [f"SPH/Particle spacing={A_MM / n}", "Time/Snapshot interval=0"], threads)
        d = probes(out)
        T = d["t"] * np.sqrt(2 * G / A_MM)
        _, err = front_errors(T, d["front"] / A_MM, Te, Ze)
        mm[n] = cost_of(info)
        mm[n].update({"front_error_max": float(np.max(np.abs(err))), "front_error_mean": float(np.mean(err))})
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


# The time-step variants: (group, integrator, CFL, sound speed factor). The case files' defaults are
# symplectic at CFL 0.6 (`SPH/Time stepping/CFL = 0`) and a sound speed 10 sqrt(g H).
TIME_STEP_VARIANTS = ([("CFL", "symplectic", c, 10) for c in (0.3, 0.45, 0.6, 0.75, 0.9, 1.2, 1.5)]
                      + [("sound speed", "symplectic", 0.6, f) for f in (5, 7, 14, 20)]
                      + [("RK4", "rk4", c, 10) for c in (0.6, 1.2, 1.8, 2.4)])
# Which variants each case runs (all of them unless listed): the finer Zhou run and the standing
# wave, which cost 5-10 times more, take a subset.
TIME_STEP_SUBSETS = {"zhou_100": [("CFL", "symplectic", c, 10) for c in (0.3, 0.6, 0.9, 1.2)],
                     "resonant": [("CFL", "symplectic", c, 10) for c in (0.6, 0.9, 1.2)],
                     "standing_50": ([("CFL", "symplectic", c, 10) for c in (0.3, 0.6, 0.9, 1.2)]
                                     + [("sound speed", "symplectic", 0.6, f) for f in (5, 7, 20)]
                                     + [("RK4", "rk4", c, 10) for c in (1.2, 2.4)])}


def variant_key(integrator, cfl, factor):
    """The name of a time-step variant's run (and its key in time_step_results.json)."""
    return f"{integrator}_cfl{cfl}_c{factor}"


def reference_key(runs):
    """The run each case's others are compared with: the smallest symplectic CFL at the default
    sound speed (0.3; 0.6 for the resonant sloshing, whose independent reference is the FNPT tank)."""
    cfl = min(r["cfl"] for r in runs.values() if r["group"] == "CFL")
    return variant_key("symplectic", cfl, 10)


def time_step_study(a):
    """Accuracy against cost of the SPH time step: the acoustic CFL number, the numerical sound
    speed (which sets the step through the CFL, dt = CFL h / (c0 + |u|max)) and the integrator."""
    threads = [f"--threads={a.threads}"]
    norm = 1000 * G * H_ZHOU
    exp1 = refdata("dambreak_zhou_buchner_pressure_P1_exp.csv")
    Tx, Px = exp1["T_t_sqrt_g_over_H"], exp1["p1_over_rho_g_H"]
    exp = {"impact_T": impact_time(Tx, Px), "mean_3_5": window_mean(Tx, Px, 3, 5)}
    mm_exp = refdata("martin_moyce_1952_surge_front_a2.25in_pysph.csv")
    Te, Ze = first_two(mm_exp)
    from validate_sph_motion import standing_metrics  # noqa: E402 (the standing-wave report's analysis)

    # The Zhou runs go to T = 5.3, so that the pressure noise over 3 <= T <= 5 has its moving average.
    zhou_end = f"Time/End time={5.3 / np.sqrt(G / H_ZHOU):.4f}"
    cases = {"zhou_50": ("dambreak_zhou.prm", [f"SPH/Particle spacing={H_ZHOU / 50}", zhou_end]),
             "zhou_100": ("dambreak_zhou.prm", [f"SPH/Particle spacing={H_ZHOU / 100}", zhou_end]),
             "mm_50": ("dambreak_martin_moyce.prm", [f"SPH/Particle spacing={A_MM / 50}"]),
             "standing_50": ("standing_wave.prm", []),
             "resonant": ("sloshing_resonant.prm", [])}
    # The resonant sloshing's reference: the FNPT tank on the same case (validate_sph_motion.py does
    # the same comparison at the default step).
    fnpt_out = os.path.join(a.work, "dt_fnpt_sloshing_resonant")
    info = run(a.build, "fnpt_sloshing_resonant.prm", fnpt_out, ["Time/Snapshot interval=0"], threads)
    if info["status"] != "ok":
        sys.exit(f"cost_accuracy.py: the FNPT run {fnpt_out} stopped: {info.get('message')}")
    fnpt = probes(fnpt_out)

    def metrics(case, out, info):
        d = probes(out)
        if case.startswith("zhou"):
            T = d["t"] * np.sqrt(G / H_ZHOU)
            m = {probe: sensor_metrics(T, d[probe] / norm, exp["impact_T"], exp["mean_3_5"])
                 for probe in ("P1", "P1_adami")}
            m["P1_noise_3_5"] = highpass_rms(T, d["P1"] / norm, 3, 5)[0] if T[-1] >= 5.2 else float("nan")
            return m
        if case.startswith("mm"):
            T = d["t"] * np.sqrt(2 * G / A_MM)
            _, err = front_errors(T, d["front"] / A_MM, Te, Ze)
            return {"front_error_max": float(np.max(np.abs(err))), "front_error_mean": float(np.mean(err)),
                    "T": T.tolist(), "Z": (d["front"] / A_MM).tolist()}
        if case == "resonant":
            # Normalised L2 difference of the left-wall elevation (zeroed at rest) from FNPT's, 0-10 s.
            t, eta = d["t"], d["left"] - d["left"][0]
            m = t <= 10
            ef = np.interp(t[m], fnpt["t"], fnpt["left"])
            return {"l2_vs_fnpt": float(np.sqrt(np.sum((eta[m] - ef) ** 2) / np.sum(ef ** 2))),
                    "largest_crest": float(np.max(eta[m])), "eta": eta[m].tolist(), "t": t[m].tolist()}
        m = standing_metrics(out)
        return {k: m[k] for k in ("period", "period_linear", "period_error", "decay_rate", "decay_rate_viscous_law", "nu")}

    results = {"threads": a.threads, "experiment_zhou": exp, "cases": {}}
    for case, (case_file, sets) in cases.items():
        runs = {}
        for v in TIME_STEP_SUBSETS.get(case, TIME_STEP_VARIANTS):
            group, integrator, cfl, factor = v
            key = variant_key(integrator, cfl, factor)
            out = os.path.join(a.work, f"dt_{case}_{key}")
            info = run(a.build, case_file, out,
                       sets + ["Time/Snapshot interval=0", f"SPH/Time stepping/Integrator={integrator}",
                               f"SPH/Time stepping/CFL={cfl}", f"SPH/Sound speed factor={factor}"], threads)
            r = cost_of(info)
            r.update({"group": group, "integrator": integrator, "cfl": cfl, "sound_speed_factor": factor,
                      "message": info.get("message", ""),
                      "shifting_steps_beyond_limit": info.get("shifting_steps_beyond_limit"),
                      "force_evaluations": info.get("force_evaluations")})
            if info["status"] == "ok":
                r.update(metrics(case, out, info))
            runs[key] = r
        ref = runs[reference_key(runs)]
        for r in runs.values():
            r["reference"] = reference_key(runs)
            if r["status"] != "ok" or ref["status"] != "ok":
                continue
            if case.startswith("zhou"):
                for probe in ("P1", "P1_adami"):
                    r[probe]["impact_vs_reference"] = r[probe]["impact_T"] / ref[probe]["impact_T"] - 1
                    r[probe]["mean_vs_reference"] = r[probe]["mean_3_5"] / ref[probe]["mean_3_5"] - 1
            elif case.startswith("mm"):
                sel = (np.array(ref["T"]) >= 2) & (np.array(ref["T"]) <= 5)
                Tr, Zr = np.array(ref["T"])[sel], np.array(ref["Z"])[sel]
                r["front_vs_reference_max"] = float(np.max(np.abs(np.interp(Tr, r["T"], r["Z"]) / Zr - 1)))
            elif case == "resonant":
                er = np.array(ref["eta"])
                r["l2_vs_reference"] = float(np.sqrt(np.sum((np.interp(ref["t"], r["t"], r["eta"]) - er) ** 2)
                                                     / np.sum(er ** 2)))
            else:
                r["period_vs_reference"] = r["period"] / ref["period"] - 1
                r["decay_vs_reference"] = r["decay_rate"] / ref["decay_rate"] - 1
        for r in runs.values():
            for series in ("T", "Z", "t", "eta"):
                r.pop(series, None)
        results["cases"][case] = runs
        print_time_step_rows(case, runs)
    with open(os.path.join(a.out, "time_step_results.json"), "w") as f:
        json.dump(results, f, indent=1)
    plot_time_step(a, results)


def print_time_step_rows(case, runs):
    for key, r in runs.items():
        head = f"{case} {key}: {r['status']}, {r['steps']} steps, {r['wall_seconds_per_simulated_second']:.2f} s/s"
        if r["status"] != "ok" or runs[r["reference"]]["status"] != "ok":
            print(head, r["message"][:200] or f"(the reference run {r['reference']} failed)")
        elif case.startswith("zhou"):
            print(head, f"impact {100 * r['P1']['impact_error']:+.1f} %, centre {100 * r['P1']['mean_error']:+.1f} %, "
                  f"lowered {100 * r['P1_adami']['mean_error']:+.1f} %, noise {r['P1_noise_3_5']:.3f}, "
                  f"vs ref: impact {100 * r['P1']['impact_vs_reference']:+.2f} %, lowered mean "
                  f"{100 * r['P1_adami']['mean_vs_reference']:+.2f} %, lowered impact "
                  f"{100 * r['P1_adami']['impact_vs_reference']:+.2f} %")
        elif case.startswith("mm"):
            print(head, f"front max {100 * r['front_error_max']:.1f} %, vs ref {100 * r['front_vs_reference_max']:.2f} %")
        elif case == "resonant":
            print(head, f"L2 vs FNPT {100 * r['l2_vs_fnpt']:.1f} %, largest crest {r['largest_crest']:.4f} m, "
                  f"L2 vs ref {100 * r['l2_vs_reference']:.1f} %")
        else:
            print(head, f"period {100 * r['period_error']:+.2f} %, decay {r['decay_rate']:.4f} 1/s "
                  f"(law {r['decay_rate_viscous_law']:.4f}), vs ref: period {100 * r['period_vs_reference']:+.3f} %, "
                  f"decay {100 * r['decay_vs_reference']:+.1f} %")


def plot_time_step(a, results):
    """One panel per knob (symplectic CFL, sound speed, RK4 CFL): each quantity's |difference| from
    the case's run at the smallest symplectic step, and on the right axis the force evaluations
    against the default run (symplectic, CFL 0.6, c0 = 10 sqrt(g H)), the cost that does not drift
    with the machine's speed. Differences below the axis floor (1e-3 %) are drawn on it, hollow."""
    noise = lambda r: r["P1_noise_3_5"] / results["cases"]["zhou_50"][r["reference"]]["P1_noise_3_5"] - 1  # noqa: E731
    quantities = (("zhou_50", lambda r: r["P1"]["impact_vs_reference"], "Zhou H/dp = 50: P1 impact time", "tab:blue"),
                  ("zhou_50", lambda r: r["P1_adami"]["impact_vs_reference"], "Zhou 50: impact time, lowered sensor",
                   "tab:cyan"),
                  ("zhou_50", lambda r: r["P1_adami"]["mean_vs_reference"], "Zhou 50: mean P1, lowered sensor", "tab:orange"),
                  ("zhou_50", noise, "Zhou 50: P1 noise, 3 ≤ T ≤ 5", "tab:pink"),
                  ("zhou_100", lambda r: r["P1_adami"]["mean_vs_reference"], "Zhou 100: mean P1, lowered sensor", "tab:brown"),
                  ("mm_50", lambda r: r["front_vs_reference_max"], "Martin & Moyce a/dp = 50: front, worst point", "tab:green"),
                  ("standing_50", lambda r: r["period_vs_reference"], "standing wave depth/dp = 50: period", "tab:purple"),
                  ("standing_50", lambda r: r["decay_vs_reference"], "standing wave: kinetic-energy decay rate", "tab:red"),
                  ("resonant", lambda r: r["l2_vs_reference"], "resonant sloshing: wall elevation (L2)", "0.3"))
    panels = (("CFL", "cfl", "acoustic CFL number (symplectic, c0 = 10 sqrt(gH))"),
              ("sound speed", "sound_speed_factor", "c0 / sqrt(g H) (symplectic, CFL 0.6)"),
              ("RK4", "cfl", "acoustic CFL number (RK4, c0 = 10 sqrt(gH))"))
    floor = 1e-3
    fig, axes = plt.subplots(1, 3, figsize=(16, 5.4))
    for ax, (group, knob, xlabel) in zip(axes, panels):
        for case, get, label, color in quantities:
            runs = results["cases"].get(case, {})
            sel = [r for r in runs.values() if r["group"] == group]
            if group == "sound speed" and sel:
                sel.append(runs["symplectic_cfl0.6_c10"])  # the default sound speed, a point of this panel
            sel = sorted([r for r in sel if r["status"] == "ok"
                          and variant_key(r["integrator"], r["cfl"], r["sound_speed_factor"]) != r["reference"]],
                         key=lambda r: r[knob])
            if not sel:
                continue
            x = np.array([r[knob] for r in sel])
            y = np.array([100 * abs(get(r)) for r in sel])
            ax.plot(x, np.maximum(y, floor), "-", color=color, lw=1, label=label)
            ax.plot(x[y >= floor], y[y >= floor], "o", color=color, ms=4)
            ax.plot(x[y < floor], np.full((y < floor).sum(), floor), "o", mfc="none", color=color, ms=4)
        twin = ax.twinx()
        for case, style in (("zhou_50", "--"), ("standing_50", ":")):
            runs = results["cases"][case]
            base = runs["symplectic_cfl0.6_c10"]
            sel = [r for r in runs.values() if r["group"] == group and r["status"] == "ok"]
            if group == "sound speed":
                sel.append(base)
            sel = sorted(sel, key=lambda r: r[knob])
            # the same simulated time in every run of a case: the ratio of the counts
            twin.plot([r[knob] for r in sel], [r["force_evaluations"] / base["force_evaluations"] for r in sel], style,
                      color="k", lw=0.9, label=f"force evaluations, {case.replace('_', ' ')} (right axis)")
        twin.set_ylim(0, 4.5)
        twin.set_ylabel("force evaluations / those of the default run")
        twin.legend(fontsize=6, loc="upper right")
        ax.set_yscale("log")
        ax.set_ylim(floor * 0.7, 300)
        ax.set_xlabel(xlabel)
        ax.set_ylabel("|difference| from symplectic CFL 0.3, c0 = 10 sqrt(gH) [%]\n(resonant sloshing: CFL 0.6)", fontsize=8)
        ax.set_title(f"by {group}", fontsize=9)
        ax.grid(alpha=0.3, which="both")
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, fontsize=7, loc="lower center", ncol=5)
    fig.tight_layout(rect=(0, 0.1, 1, 1))
    fig.savefig(os.path.join(a.out, "time_step.png"), dpi=120)
    plt.close(fig)


def fnpt_flume(a):
    """Wave height and phase along a 12-wavelength FNPT flume against linear theory, by resolution."""
    depth, omega, stroke = 1.0, 3.13, 0.01
    period = 2 * np.pi / omega
    k = wavenumber(omega, depth)
    wavelength = 2 * np.pi / k
    kh = k * depth
    height_tf = stroke * 2 * (np.cosh(2 * kh) - 1) / (np.sinh(2 * kh) + 2 * kh)  # piston, seed eq. 3.53
    cg = omega / k / 2 * (1 + 2 * kh / np.sinh(2 * kh))
    length = 14 * wavelength  # 12 wavelengths and a two-wavelength damping zone
    x1, x9 = 1 * wavelength, 9 * wavelength
    t_end = 4 + x9 / cg + 12 * period  # ramp, front at 9 L, then 12 periods
    window = (t_end - 6 * period, t_end)
    # (nodes per wavelength, steps per period, filter interval): the case's 5-point filter every 10
    # steps, and no filter, by mesh; and without the filter by time step.
    variants = ([(n, 50, 10) for n in (8, 12, 16, 24, 32)] + [(n, 50, 0) for n in (8, 12, 16, 24, 32)]
                + [(16, 25, 0), (16, 100, 0)])
    results = {"threads": a.threads, "wavelength": wavelength, "height_transfer_function": height_tf,
               "gauges": [x1, x9], "window": list(window), "runs": {}}
    rows = []
    for nodes, steps, filt in variants:
        cells = int(round(nodes / 2 * length / wavelength))
        out = os.path.join(a.work, f"fnpt_{nodes}_{steps}_{filt}")
        sets = [f"Geometry/Length={length:.4f}", f"FNPT/Mesh/Cells along x={cells}",
                f"FNPT/Time stepping/Steps per period={steps}", f"FNPT/Time stepping/Filter interval={filt}",
                f"Wavemaker/Stroke={stroke}",
                f"Absorption/Damping zone/Length={2 * wavelength:.4f}", f"Time/End time={t_end:.3f}",
                "Time/Snapshot interval=0", "Time/Probe interval=0.02",
                f"Probes/Gauges=g1: {x1:.4f}; g9: {x9:.4f}", "Probes/Pressure=", "Probes/Velocity="]
        info = run(a.build, "fnpt_flume_regular.prm", out, sets, [f"--threads={a.threads}"])
        if info["status"] != "ok":
            sys.exit(f"cost_accuracy.py: the FNPT run {out} stopped: {info.get('message')}")
        d = probes(out)
        b1 = harmonics(d["t"], d["g1"], omega, *window)[0]
        b9 = harmonics(d["t"], d["g9"], omega, *window)[0]
        # Phase of B ~ e^{-i k x}: the phase lost from x1 to x9 against k (x9 - x1).
        dphase = np.angle(b1 / b9)
        dphase_lin = (k * (x9 - x1)) % (2 * np.pi)
        phase_err = (dphase - dphase_lin + np.pi) % (2 * np.pi) - np.pi
        r = {"nodes_per_wavelength": nodes, "steps_per_period": steps, "filter_interval": filt, "cells_along_x": cells,
             "wall_seconds": info["wall_seconds"], "wall_seconds_per_period": info["wall_seconds"] / (t_end / period),
             "height_error_1L": 2 * abs(b1) / height_tf - 1, "height_error_9L": 2 * abs(b9) / height_tf - 1,
             "phase_error_1L_to_9L_deg": float(np.degrees(phase_err))}
        results["runs"][f"{nodes}_{steps}_{filt}"] = r
        rows.append(r)
        print(f"  {nodes} nodes/L, {steps} steps/T, filter every {filt}: {r['wall_seconds_per_period']:.3f} s per period, height "
              f"{100 * r['height_error_1L']:+.2f} % (1 L) {100 * r['height_error_9L']:+.2f} % (9 L), phase "
              f"{r['phase_error_1L_to_9L_deg']:+.2f} deg over 8 L", flush=True)
    with open(os.path.join(a.out, "fnpt_results.json"), "w") as f:
        json.dump(results, f, indent=1)
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.4))
    groups = (([r for r in rows if r["steps_per_period"] == 50 and r["filter_interval"] == 10], "o-", "tab:red",
               "nodes per wavelength, filter every 10 steps", "nodes_per_wavelength"),
              ([r for r in rows if r["steps_per_period"] == 50 and r["filter_interval"] == 0], "o-", "tab:blue",
               "nodes per wavelength, no filter", "nodes_per_wavelength"),
              (sorted([r for r in rows if r["nodes_per_wavelength"] == 16 and r["filter_interval"] == 0],
                      key=lambda r: r["steps_per_period"]), "s--", "tab:green",
               "steps per period (16 nodes per wavelength, no filter)", "steps_per_period"))
    for group, style, color, what, key in groups:
        c = [r["wall_seconds_per_period"] for r in group]
        ax1.plot(c, [max(100 * abs(r["height_error_9L"]), 1e-3) for r in group], style, color=color, label=f"9 L, by {what}")
        ax1.plot(c, [max(100 * abs(r["height_error_1L"]), 1e-3) for r in group], style, color=color, alpha=0.4,
                 label=f"1 L, by {what}")
        ax2.plot(c, [max(abs(r["phase_error_1L_to_9L_deg"]), 1e-3) for r in group], style, color=color, label=f"by {what}")
        for r, x in zip(group, c):
            ax1.annotate(str(r[key]), (x, max(100 * abs(r["height_error_9L"]), 1e-3)), textcoords="offset points",
                         xytext=(3, 3), fontsize=7, color=color)
    for ax in (ax1, ax2):
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(f"wall seconds per wave period ({a.threads} threads)")
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=7)
    ax1.set_ylabel("|wave height error| against the transfer function [%]")
    ax1.set_title("FNPT flume, kh = %.2f: wave height 1 and 9 wavelengths out" % kh, fontsize=9)
    ax2.set_ylabel("|phase error| from 1 L to 9 L [deg]")
    ax2.set_title("phase against linear dispersion over 8 wavelengths", fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "fnpt_cost_accuracy.png"), dpi=120)
    plt.close(fig)


if __name__ == "__main__":
    main()
