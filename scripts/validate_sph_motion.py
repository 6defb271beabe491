#!/usr/bin/python3
"""Validation of the SPH solver in motion (issue 3): standing wave, linear / resonant / random
sloshing, SPHERIC benchmark 10, the regular-wave piston flume and the solitary-wave run-up.

Each case is run with `hyflume run` (single-threaded by default, so that two validations can share
the machine) into docs/validation/work/motion/<run>/ (a finished run is reused), then compared
with its independent reference; figures, results.json and README.md land in
docs/validation/sph_<case>/.

usage: validate_sph_motion.py [--build build] [--threads 1] [--only standing_wave,sloshing_linear,...]
                              [--analyse-only] [--set ENTRY=VALUE]... [--work DIR] [--reports DIR]
--set adds a case entry to every SPH run (not to the FNPT runs they are compared with), e.g.
--set "SPH/Time stepping/CFL=0.9", after the run's own entries (so it overrides them: do not set
an entry that a run varies, such as SPHERIC 10's sound speed). It needs a --work of its own
(finished runs there are reused, whatever they were run with: one folder per setting) and a
--reports folder, so that the committed reports are not overwritten.
References (all independent of this code):
  standing   linear standing wave: omega^2 = g k tanh(k d); viscous decay of the kinetic energy
             exp(-4 nu k^2 t), nu = alpha c0 h / 8 (seed eq. 5.11; Monaghan 2005)
  sloshing   linear analytic sloshing of a horizontally excited tank (seed eqs. 5.6-5.9, Faltinsen
             1978), printed by `hyflume reference sloshing` (waves::LinearSloshingTank, tested
             against an independent Runge-Kutta integration of the modal equations)
  spheric10  SPHERIC benchmark 10 experiment (water, low filling), ../shared/refdata
  flume      linear piston transfer function (Dean & Dalrymple 1984, seed eq. 3.53), linear
             dispersion, Goda & Suzuki (1976) two-gauge reflection analysis
  solitary   Su & Mirie (1980) third-order run-up R/d = 2e + e^2/2 + 3e^3/4; celerity sqrt(g(d+H))
"""
import argparse
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)
from refdata import case_entry, probe_reading, probes, refdata, run_hyflume, run_info  # noqa: E402
from spectrum import amplitude_spectrum  # noqa: E402

import numpy as np  # noqa: E402
import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

G = 9.81
WORK = os.path.join(ROOT, "docs", "validation", "work", "motion")
REPORTS = os.path.join(ROOT, "docs", "validation")  # each case's report goes to REPORTS/sph_<case>/
EXTRA_SETS = []  # --set: case entries added to every SPH run
# SPHERIC 10 is run this many times, with c0 changed by 0, 1, ... parts in 1e9: its impact
# peaks are chaotic, and the mean over the runs is the figure judged.
SPHERIC10_RUNS = 12
SPHERIC10_C0_DOUBLED_RUNS = 4
# The same runs read as a probe with `Probes/Pressure wet fraction` set to each of these would read
# them (dry, 0, where the sensor's column sensor_wet is below the fraction): only the probe differs.
SPHERIC10_WET_FRACTIONS = (0.1, 0.2, 0.3, 0.5)

# name -> (case file, --set overrides). The same list is what was run for the committed numbers.
OMEGA1 = float(np.sqrt(G * np.pi / 2 * np.tanh(np.pi / 2)))  # 2 m tank, 1 m deep
RUNS = {
    "standing_50": ("standing_wave", []),
    "standing_100": ("standing_wave", ["SPH/Particle spacing=0.01", "Time/End time=7"]),
    "sloshing_lin_50": ("sloshing_linear", ["Time/End time=20"]),
    "sloshing_lin_100": ("sloshing_linear", ["SPH/Particle spacing=0.01"]),
    "sloshing_below_50": ("sloshing_linear", ["Time/End time=20", "Tank motion/Angular frequency=1.8780"]),
    # at resonance a = 0.05 m grows into violent sloshing, breaking and spilling over the rim (a
    # robustness run: until stop 13 it blew up at 12.2-18.5 s): the spectrum at omega_1 uses a = 0.01 m
    "sloshing_at_50": ("sloshing_linear", ["Time/End time=20", "Tank motion/Angular frequency=3.7560"]),
    "sloshing_at_50_a01": ("sloshing_linear", ["Time/End time=20", "Tank motion/Angular frequency=3.7560",
                                               "Tank motion/Amplitude=0.01"]),
    "sloshing_above_50": ("sloshing_linear", ["Time/End time=20", "Tank motion/Angular frequency=5.6340"]),
    "sloshing_lin_100_a02": ("sloshing_linear", ["SPH/Particle spacing=0.01", "Tank motion/Amplitude=0.02"]),
    # the FNPT tank on the same scenes (cross-validation; docs/fnpt.md)
    "fnpt_sloshing_linear": ("fnpt_sloshing_linear", []),
    "fnpt_sloshing_linear_a02": ("fnpt_sloshing_linear", ["Geometry/Tank motion/Amplitude=0.02"]),
    "fnpt_sloshing_resonant": ("fnpt_sloshing_resonant", []),
    "fnpt_flume_at_sph_gauges": ("fnpt_flume_regular", ["Time/End time=30",
                                                        "Probes/Gauges=G2L: 10.52; G2.5L: 13.15; G3L: 15.78"]),
    "solitary_01": ("solitary_wall", ["SPH/Particle spacing=0.02", "Wavemaker/Wave height=0.05"]),
    "solitary_02": ("solitary_wall", ["SPH/Particle spacing=0.02", "Wavemaker/Wave height=0.1"]),
    "solitary_03": ("solitary_wall", ["SPH/Particle spacing=0.02", "Wavemaker/Wave height=0.15"]),
    "solitary_02_50": ("solitary_wall", ["Wavemaker/Wave height=0.1"]),  # depth/dp = 50
    "solitary_01_50": ("solitary_wall", ["Wavemaker/Wave height=0.05"]),
    "solitary_03_50": ("solitary_wall", ["Wavemaker/Wave height=0.15"]),
    # the same with Goring's first-order (sech^2) target instead of the third-order default
    "solitary_01_first": ("solitary_wall", ["SPH/Particle spacing=0.02", "Wavemaker/Wave height=0.05",
                                            "Wavemaker/Solitary theory=first-order"]),
    "solitary_02_first": ("solitary_wall", ["SPH/Particle spacing=0.02", "Wavemaker/Wave height=0.1",
                                            "Wavemaker/Solitary theory=first-order"]),
    "solitary_03_first": ("solitary_wall", ["SPH/Particle spacing=0.02", "Wavemaker/Wave height=0.15",
                                            "Wavemaker/Solitary theory=first-order"]),
    "solitary_02_50_first": ("solitary_wall", ["Wavemaker/Wave height=0.1", "Wavemaker/Solitary theory=first-order"]),
    "flume_25": ("wave_flume_regular", []),
    "flume_50": ("wave_flume_regular", ["SPH/Particle spacing=0.02"]),
    "spheric10": ("sloshing_spheric10", []),
    # the same with the case's c0 changed by k parts in 1e9: a perturbation far below anything
    # physical, for the spread of the (chaotic) impact peaks
    **{f"spheric10_r{k}": ("sloshing_spheric10",
                           [f"SPH/Sound speed={float(case_entry('sloshing_spheric10.prm', 'Sound speed')) * (1 + k * 1e-9):.12f}"])
       for k in range(1, SPHERIC10_RUNS)},
    # and with c0 doubled, k = 0..3: does the numerical sound speed set the peaks?
    **{f"spheric10_c2_r{k}": ("sloshing_spheric10",
                              [f"SPH/Sound speed={2 * float(case_entry('sloshing_spheric10.prm', 'Sound speed')) * (1 + k * 1e-9):.12f}"])
       for k in range(SPHERIC10_C0_DOUBLED_RUNS)},
    "resonant": ("sloshing_resonant", []),
    "random": ("sloshing_random", []),
}


class MissingRun(Exception):
    pass


ANALYSE_ONLY = False


def run(build, name, threads):
    out = os.path.join(WORK, name)
    info = os.path.join(out, "run.json")
    if os.path.exists(info) and run_info(out).get("status") == "ok":
        return out
    if ANALYSE_ONLY:
        raise MissingRun(name)
    case, sets = RUNS[name]
    if not case.startswith("fnpt_"):
        sets = sets + EXTRA_SETS
    cmd = [os.path.join(build, "app", "hyflume"), "run", os.path.join(ROOT, "cases", case + ".prm"),
           "--out", out, "--threads", str(threads), "--set", "Time/Snapshot interval=0"]
    for s in sets:
        cmd += ["--set", s]
    print("running", " ".join(cmd), flush=True)
    with open(out + ".log", "w") as log:
        run_hyflume(cmd, stdout=log, stderr=subprocess.STDOUT, check=False)
    return out


def params(out):
    return run_info(out)["parameters"]


def cost(out):
    i = run_info(out)
    keys = ["wall_seconds", "steps", "particles", "particle_steps_per_second", "threads", "time_shares",
            "wall_seconds_per_simulated_second"]
    return {k: i.get(k) for k in keys if k in i}


def report_dir(case):
    d = os.path.join(REPORTS, "sph_" + case)
    os.makedirs(d, exist_ok=True)
    return d


def elevation(p, gauge):
    """Free-surface elevation from an SPH water-column gauge, zeroed on its reading at rest (t = 0):
    the weakly compressible column stands rho0 g d^2 / (2 rho0 c0^2) (about 2.5 mm at d = 1 m, 1 %
    compression at the bottom) below the incompressible still-water level."""
    return p[gauge] - p[gauge][0]


def zero_up_crossings(t, y):
    s = np.where((y[:-1] < 0) & (y[1:] >= 0))[0]
    return t[s] - y[s] * (t[s + 1] - t[s]) / (y[s + 1] - y[s])


def local_maxima(t, y):
    i = np.where((y[1:-1] > y[:-2]) & (y[1:-1] >= y[2:]))[0] + 1
    # parabolic refinement
    tm, ym = [], []
    for k in i:
        a, b, c = y[k - 1], y[k], y[k + 1]
        den = a - 2 * b + c
        off = 0.5 * (a - c) / den if den != 0 else 0.0
        tm.append(t[k] + off * (t[k + 1] - t[k]))
        ym.append(b - 0.25 * (a - c) * off)
    return np.array(tm), np.array(ym)


def write_report(case, title, intro, rows, notes, results):
    d = report_dir(case)
    if EXTRA_SETS:
        results = dict(results, extra_sets=EXTRA_SETS)
    with open(os.path.join(d, "results.json"), "w") as f:
        json.dump(results, f, indent=1)
    with open(os.path.join(d, "README.md"), "w") as f:
        sets = "".join(f' --set "{e}"' for e in EXTRA_SETS)
        f.write(f"# {title}\n\n{intro}\n\nGenerated by `scripts/validate_sph_motion.py --only {case}{sets}`.\n\n")
        f.write("| check | SPH | reference | criterion | met |\n|---|---|---|---|---|\n")
        for r in rows:
            f.write("| " + " | ".join(str(c) for c in r) + " |\n")
        f.write("\n" + notes + "\n")


# ---------------------------------------------------------------------------------------------
STANDING_L, STANDING_D, STANDING_A = 2.0, 1.0, 0.1  # cases/standing_wave.prm


def standing_metrics(out):
    """Period and kinetic-energy decay of a run of cases/standing_wave.prm, with their references:
    the linear period 2 pi / omega, omega^2 = g k tanh(k d), k = pi / L, and the viscous decay rate
    4 nu k^2 of seed eq. 5.11 with nu = alpha c0 h / 8 (Monaghan 2005). Also used by
    scripts/cost_accuracy.py --time-step."""
    k = np.pi / STANDING_L
    omega = np.sqrt(G * k * np.tanh(k * STANDING_D))
    T = 2 * np.pi / omega
    p, info = probes(out), run_info(out)
    t, eta = p["t"], elevation(p, "left")
    up = zero_up_crossings(t, eta - np.mean(eta))
    Tm = float(np.mean(np.diff(up))) if len(up) > 2 else float("nan")
    # viscous decay: kinetic energy E_k ~ exp(-4 nu k^2 t) [1 + cos(2 omega t)] (seed eq. 5.11)
    ek = p["kinetic_energy"]
    tm, ym = local_maxima(t, ek)
    keep = ym > 0.2 * ek.max()
    rate = float(-np.polyfit(tm[keep], np.log(ym[keep]), 1)[0]) if keep.sum() >= 2 else float("nan")
    h = float(info["derived"]["smoothing_length"])
    alpha = float(info["parameters"]["SPH"]["Artificial viscosity"])
    c0 = float(info["derived"]["sound_speed"])
    nu = alpha * c0 * h / 8
    return {"period": Tm, "period_linear": T, "period_error": Tm / T - 1, "decay_rate": rate,
            "decay_rate_viscous_law": 4 * nu * k * k, "nu": nu, "omega": omega, "t": t, "eta": eta, "ek": ek}


def standing(build, threads):
    rows, res = [], {}
    fig, ax = plt.subplots(2, 1, figsize=(8, 7))
    L, a = STANDING_L, STANDING_A
    k = np.pi / L
    for name, n in (("standing_50", 50), ("standing_100", 100)):
        out = run(build, name, threads)
        m = standing_metrics(out)
        Tm, T, err, rate, rate_th, nu = (m[key] for key in ("period", "period_linear", "period_error", "decay_rate",
                                                             "decay_rate_viscous_law", "nu"))
        omega, t, eta, ek = m["omega"], m["t"], m["eta"], m["ek"]
        rows.append((f"period, depth/dp = {n}", f"{Tm:.4f} s ({100 * err:+.2f} %)", f"{T:.4f} s (linear)",
                     "within 1 %", "yes" if abs(err) < 0.01 else "**no**"))
        rows.append((f"kinetic-energy decay rate, depth/dp = {n}", f"{rate:.4f} 1/s",
                     f"4 nu k^2 = {rate_th:.4f} 1/s (nu = alpha c0 h / 8 = {nu:.2e} m^2/s)", "reported", "-"))
        res[name] = {"period": Tm, "period_linear": T, "period_error": err, "decay_rate": rate,
                     "decay_rate_viscous_law": rate_th, "nu": nu, "cost": cost(out)}
        ax[0].plot(t, eta, label=f"SPH depth/dp = {n}")
        ax[1].semilogy(t, ek / ek[0], label=f"SPH depth/dp = {n}")
        ax[1].semilogy(t, np.exp(-rate_th * t) * (1 + np.cos(2 * omega * t)) / 2, "--", lw=0.8,
                       label=f"eq. 5.11, nu = {nu:.1e}")
    # eta = -a cos(k x) sin(omega t) from the potential of seed eq. 5.10 (flat surface at t = 0)
    ax[0].plot(t, -a * np.cos(k * 0.05) * np.sin(omega * t), "k:", lw=0.8, label="linear theory")
    ax[0].set_ylabel("eta at x = 0.05 m [m]")
    ax[0].legend(fontsize=8)
    ax[1].set_ylabel("E_k / E_k(0)")
    ax[1].set_xlabel("t [s]")
    ax[1].set_ylim(1e-3, 2)
    ax[1].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(report_dir("standing_wave"), "standing_wave.png"), dpi=110)
    write_report("standing_wave", "SPH standing wave (cases/standing_wave.prm)",
                 "Tank 2 m, depth 1 m, first mode with amplitude a = 0.1 m (kA = 0.157), started from the "
                 "linear velocity field with a flat surface (seed §5.3.2, eq. 5.10); no forcing.",
                 rows, "The gauge at x = 0.05 m (water-column height) is the elevation; the period is the mean "
                 "interval of its zero up-crossings. The decay rate is fitted to the maxima of the kinetic "
                 "energy; eq. 5.11 accounts for the artificial viscosity only (the delta-SPH diffusion and the "
                 "particle disorder add to it). Figure: `standing_wave.png`.", res)


def sloshing_reference(build, omega, x, t_end, a=0.05, L=2.0, d=1.0):
    cmd = [os.path.join(build, "app", "hyflume"), "reference", "sloshing", "--length", str(L), "--depth", str(d),
           "--amplitude", str(a), "--omega", str(omega), "--x", str(x), "--t-end", str(t_end), "--dt", "0.005"]
    txt = run_hyflume(cmd, capture_output=True, text=True, check=True).stdout
    rows = [r.split(",") for r in txt.strip().splitlines() if r and not r.startswith("#")]
    head = rows[0]
    data = np.array([[float(v) for v in r] for r in rows[1:]])
    return {h: data[:, i] for i, h in enumerate(head)}


def sloshing(build, threads):
    rows, res = [], {}
    fig, ax = plt.subplots(2, 1, figsize=(9, 7))
    for name, n in (("sloshing_lin_50", 50), ("sloshing_lin_100", 100)):
        out = run(build, name, threads)
        p = probes(out)
        omega = float(params(out)["Tank motion"]["Angular frequency"])
        ref = sloshing_reference(build, omega, 0.05, 20)
        m = p["t"] <= 10
        er = np.interp(p["t"][m], ref["t"], ref["eta"])
        es = elevation(p, "left")[m]
        l2 = float(np.sqrt(np.sum((es - er) ** 2) / np.sum(er ** 2)))
        rows.append((f"left-wall elevation, 0-10 s, depth/dp = {n}", f"normalised L2 error {100 * l2:.1f} %",
                     "linear analytic (seed eqs. 5.6-5.9)", "within 10 % at depth/dp = 100",
                     ("yes" if l2 < 0.10 else "**no**") if n == 100 else "-"))
        res[name] = {"l2": l2, "cost": cost(out)}
        ax[0].plot(p["t"], elevation(p, "left"), lw=1, label=f"SPH depth/dp = {n}")
    ax[0].plot(ref["t"], ref["eta"], "k--", lw=0.8, label="linear analytic")
    # The same tank in the FNPT solver (fully nonlinear potential flow): at a = 0.05 m the response
    # (0.15 m, k A = 0.2) is nonlinear, so the linear solution is not the whole answer there.
    for fname, sname, amp in (("fnpt_sloshing_linear", "sloshing_lin_100", 0.05),
                              ("fnpt_sloshing_linear_a02", "sloshing_lin_100_a02", 0.02)):
        fo, so = probes(run(build, fname, threads)), probes(run(build, sname, threads))
        omega = 2.629205
        ref_a = sloshing_reference(build, omega, 0.05, 10, a=amp)
        m = so["t"] <= 10
        es = elevation(so, "left")[m]
        ef = np.interp(so["t"][m], fo["t"], fo["left"])
        er = np.interp(so["t"][m], ref_a["t"], ref_a["eta"])
        l2_f = float(np.sqrt(np.sum((es - ef) ** 2) / np.sum(ef ** 2)))
        l2_lin = float(np.sqrt(np.sum((es - er) ** 2) / np.sum(er ** 2)))
        l2_fl = float(np.sqrt(np.sum((ef - er) ** 2) / np.sum(er ** 2)))
        res[f"a_{amp}"] = {"sph_vs_fnpt": l2_f, "sph_vs_linear": l2_lin, "fnpt_vs_linear": l2_fl}
        if amp != 0.05:
            rows.append((f"left-wall elevation, 0-10 s, depth/dp = 100, a = {amp} m",
                         f"normalised L2 error {100 * l2_lin:.1f} %", "linear analytic", "within 10 %",
                         "yes" if l2_lin < 0.10 else "**no**"))
        rows.append((f"SPH (depth/dp = 100) vs FNPT, a = {amp} m, 0-10 s", f"normalised L2 difference {100 * l2_f:.1f} %",
                     f"FNPT vs linear: {100 * l2_fl:.1f} %", "cross-validation", "-"))
        if amp == 0.05:
            ax[0].plot(fo["t"], fo["left"], "r:", lw=1, label="FNPT (nonlinear potential flow)")
    ax[0].set_xlim(0, 20)
    ax[0].set_xlabel("t [s]")
    ax[0].set_ylabel("eta at x = 0.05 m [m]")
    ax[0].legend(fontsize=8)
    # spectra below, at and above the first natural frequency (seed Fig. 5.11)
    spectra = {}
    for name in ("sloshing_below_50", "sloshing_lin_50", "sloshing_at_50_a01", "sloshing_above_50"):
        out = run(build, name, threads)
        p = probes(out)
        omega = float(params(out)["Tank motion"]["Angular frequency"])
        w, amp = amplitude_spectrum(p["t"], elevation(p, "left"), 2.0, None)
        peak = float(w[np.argmax(amp)])
        spectra[name] = {"omega_h": omega, "omega_h_over_omega1": omega / OMEGA1, "spectral_peak": peak,
                         "peak_over_omega1": peak / OMEGA1}
        a_h = float(params(out)["Tank motion"]["Amplitude"])
        spectra[name]["amplitude"] = a_h
        ax[1].semilogy(w / OMEGA1, amp, lw=1, label=f"omega_h = {omega / OMEGA1:.2f} omega_1, a = {a_h} m")
    for k, lab in ((1, "omega_1"), (3, "omega_3")):
        wk = np.sqrt(G * k * np.pi / 2 * np.tanh(k * np.pi / 2))
        ax[1].axvline(wk / OMEGA1, color="k", ls=":", lw=0.8)
        ax[1].text(wk / OMEGA1, 1e-5, lab, fontsize=8)
    ax[1].set_xlim(0, 3)
    ax[1].set_ylim(1e-5, 1)
    ax[1].set_xlabel("omega / omega_1")
    ax[1].set_ylabel("amplitude spectrum of eta [m]")
    ax[1].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(report_dir("sloshing_linear"), "sloshing_linear.png"), dpi=110)
    res["spectra"] = spectra
    # The violent resonance (a = 0.05 m at omega_1): a robustness run, reported as it ends.
    try:
        viol = run(build, "sloshing_at_50", threads)
    except MissingRun:
        viol = os.path.join(WORK, "sloshing_at_50")
    if os.path.exists(os.path.join(viol, "run.json")):
        vi = run_info(viol)
        res["resonance_a005"] = {"status": vi["status"], "message": vi.get("message", ""),
                                 "spilled_particles": vi.get("spilled_particles", 0),
                                 "wall_reflections": vi.get("wall_reflections", 0)}
        if vi["status"] == "ok":
            what = (f"status ok: ran its 20 s; {vi.get('spilled_particles', 0)} particles spilled over the "
                    f"rim (counted, taken out), {vi.get('wall_reflections', 0)} wall crossings put back")
        else:
            what = f"status {vi['status']}: {vi.get('message', '')[:160]}"
        rows.append(("omega_h = omega_1, a = 0.05 m (violent resonance, 20 s)", what, "-",
                     "runs through, or stops with a diagnostic (exit code 3)", "-"))
    for k, v in spectra.items():
        rows.append((f"spectral peak, omega_h = {v['omega_h_over_omega1']:.2f} omega_1 (2-20 s)",
                     f"{v['peak_over_omega1']:.2f} omega_1", "seed Fig. 5.11: the excitation below omega_1, "
                     "omega_1 at resonance", "plotted", "-"))
    write_report("sloshing_linear", "SPH linear sloshing (cases/sloshing_linear.prm)",
                 "Tank 2 m, depth 1 m, X = a sin(omega_h t), a = 0.05 m, omega_h = 0.7 omega_1 (seed §5.4.1); "
                 "spectra also at 0.5, 1.0 and 1.5 omega_1 (seed Fig. 5.11), depth/dp = 50.",
                 rows, "Elevation from the water-column gauge at x = 0.05 m of the tank frame, zeroed on its "
                 "reading at rest. At the case amplitude a = 0.05 m the response (0.15 m at the wall, k A = 0.2) "
                 "is nonlinear: the fully nonlinear FNPT tank on the same case differs from the linear solution "
                 f"by {100 * res['a_0.05']['fnpt_vs_linear']:.1f} %, and SPH differs from FNPT by "
                 f"{100 * res['a_0.05']['sph_vs_fnpt']:.1f} %; at a = 0.02 m SPH is within "
                 f"{100 * res['a_0.02']['sph_vs_linear']:.1f} % of linear theory. Against linear theory at "
                 "a = 0.05 m the issue's 10 % is a test of the reference as much as of SPH. The spectra (2-20 s, "
                 "from rest) all peak at omega_1: the impulsive start excites the free first mode, which is "
                 "undamped in the linear solution and barely damped here. "
                 "Figure: `sloshing_linear.png` (time series and spectra).", res)


def resonant_and_random(build, threads):
    rows, res = [], {}
    fig, ax = plt.subplots(2, 1, figsize=(9, 7))
    out = run(build, "resonant", threads)
    p = probes(out)
    pr = params(out)["Tank motion"]
    L, d = 1.0, 0.163
    ref = sloshing_reference(build, float(pr["Angular frequency"]), 0.02, 10, a=float(pr["Amplitude"]), L=L, d=d)
    ax[0].plot(p["t"], elevation(p, "left"), lw=1, label="SPH")
    ax[0].plot(ref["t"], ref["eta"], "k--", lw=0.8, label="linear analytic (resonance: linear growth)")
    fo = probes(run(build, "fnpt_sloshing_resonant", threads))
    ax[0].plot(fo["t"], fo["left"], "r:", lw=1, label="FNPT")
    m = p["t"] <= 10
    ef = np.interp(p["t"][m], fo["t"], fo["left"])
    l2 = float(np.sqrt(np.sum((elevation(p, "left")[m] - ef) ** 2) / np.sum(ef ** 2)))
    rows.append(("resonant: SPH vs FNPT left-wall elevation, 0-10 s", f"normalised L2 difference {100 * l2:.1f} %",
                 f"FNPT largest crest {float(np.max(fo['left'])):.4f} m", "cross-validation", "-"))
    ax[0].set_ylabel("eta at x = 0.02 m [m]")
    ax[0].set_xlabel("t [s]")
    ax[0].legend(fontsize=8)
    tm, ym = local_maxima(p["t"], elevation(p, "left"))
    res["resonant"] = {"crest_times": tm.tolist()[:40], "crests": ym.tolist()[:40], "cost": cost(out)}
    rows.append(("resonant: largest left-wall crest, 0-10 s", f"{float(np.max(elevation(p, 'left'))):.4f} m",
                 f"linear analytic {float(np.max(ref['eta'])):.4f} m (no amplitude limit)", "growth plotted; "
                 "cross-validation with the FNPT tank", "-"))
    out = run(build, "random", threads)
    p = probes(out)
    ax[1].plot(p["t"], elevation(p, "left"), lw=1, label="SPH, left wall")
    ax[1].set_xlabel("t [s]")
    ax[1].set_ylabel("eta [m]")
    ax[1].legend(fontsize=8)
    res["random"] = {"max_eta": float(np.max(elevation(p, "left"))), "cost": cost(out)}
    fig.tight_layout()
    fig.savefig(os.path.join(report_dir("sloshing_resonant"), "sloshing_resonant_random.png"), dpi=110)
    write_report("sloshing_resonant", "SPH resonant and random sloshing",
                 "Resonant: tank 1 m, depth 0.163 m, a = 0.03 d at omega_1 (seed §5.3.3). Random: tank 2 m, "
                 "depth 1 m, Bretschneider tank motion (seed §5.4.2, eqs. 5.3-5.5), seeded.", rows,
                 "Figure: `sloshing_resonant_random.png`.", res)


def largest_near(p, t_exp, half=0.4):
    """Time and value of the largest SPH sensor pressure within half [s] of t_exp."""
    m = (p["t"] >= t_exp - half) & (p["t"] < t_exp + half)
    i = np.argmax(p["sensor"][m])
    return float(p["t"][m][i]), float(p["sensor"][m][i])


def spheric10(build, threads):
    out = run(build, "spheric10", threads)
    p = probes(out)
    ex = refdata("spheric_test10_sloshing_pressure_water_lowfill_exp.csv")
    order = np.argsort(ex["time_s"], kind="stable")
    te, pe = ex["time_s"][order], ex["pressure_Pa"][order]
    # the first four impact peaks of the experiment: largest pressure in each half-period window
    # of the roll motion around the expected impacts (the tank rolls with T = 1.63 s; impacts on the
    # left wall every period), found from the experiment itself
    windows = [(1.5, 3.0), (3.2, 4.7), (4.8, 6.3), (6.4, 8.0)]
    rows, peaks = [], []
    for a, b in windows:
        me = (te >= a) & (te < b)
        ie = np.argmax(pe[me])
        t_exp, p_exp = float(te[me][ie]), float(pe[me][ie])
        t_sph, p_sph = largest_near(p, t_exp)
        peaks.append({"t_exp": t_exp, "p_exp": p_exp, "t_sph": t_sph, "p_sph": p_sph})
    for k, q in enumerate(peaks):
        e = q["t_sph"] / q["t_exp"] - 1
        rows.append((f"impact {k + 1}: time", f"{q['t_sph']:.3f} s ({100 * e:+.1f} %)", f"{q['t_exp']:.3f} s",
                     "within 5 %", "yes" if abs(e) < 0.05 else "**no**"))
    me, ms = np.mean([q["p_exp"] for q in peaks]), np.mean([q["p_sph"] for q in peaks])
    rows.append(("mean of the four peak pressures (SPH every probe interval, 0.5 ms)",
                 f"{ms:.0f} Pa ({100 * (ms / me - 1):+.1f} %)", f"{me:.0f} Pa",
                 "within 30 %", "yes" if abs(ms / me - 1) < 0.3 else "**no**"))
    # The weakly compressible impact rings acoustically (single samples of +-20-50 kPa); averaged
    # over windows comparable to the experiment's sampling (its records are 2.35 ms apart in median)
    # the peaks are:
    def averaged_peaks(p, win):
        # the largest pressure within 0.4 s of each experimental peak, of the signal averaged over win
        dt = float(np.median(np.diff(p["t"])))
        nwin = max(1, int(round(win / dt)))
        f = np.convolve(p["sensor"], np.ones(nwin) / nwin, mode="same")
        pk = []
        for q in peaks:
            m = (p["t"] >= q["t_exp"] - 0.4) & (p["t"] < q["t_exp"] + 0.4)
            pk.append(float(f[m].max()))
        return pk

    for win in (0.002, 0.005):
        pk = averaged_peaks(p, win)
        mf = float(np.mean(pk))
        rows.append((f"mean of the four peaks, SPH averaged over {1000 * win:.0f} ms",
                     f"{mf:.0f} Pa ({100 * (mf / me - 1):+.1f} %)", f"{me:.0f} Pa", "within 30 %",
                     "yes" if abs(mf / me - 1) < 0.3 else "**no**"))
        for q, v in zip(peaks, pk):
            q[f"p_sph_avg_{1000 * win:.0f}ms"] = v
    # The peaks are chaotic: runs whose c0 differs by a few parts in 1e9 give other peaks. Their
    # spread over SPHERIC10_RUNS such runs, this one included:
    def impact_time_errors(p):
        return [largest_near(p, q["t_exp"])[0] / q["t_exp"] - 1 for q in peaks]

    def variant_ensemble(names, label, read=lambda pk: pk):
        """The named runs: each one's mean of the four peaks (5 ms average), its impact time errors,
        steps, capped steps and largest single (5 ms averaged) peak, and the table row of their mean.
        read: what the sensor reads, from the run's probe columns."""
        e = {"means": {}, "times": {}, "steps": [], "capped": [], "largest": 0.0}
        for name in names:
            o = run(build, name, threads)
            e["steps"].append(run_info(o)["steps"])
            e["capped"].append(run_info(o).get("shifting_steps_beyond_limit", 0))
            pk = read(probes(o))
            averaged = averaged_peaks(pk, 0.005)
            e["means"][name] = float(np.mean(averaged))
            e["largest"] = max(e["largest"], max(averaged))
            e["times"][name] = impact_time_errors(pk)
        v = np.array(list(e["means"].values()))
        e["values"], e["mean"] = v, float(v.mean())
        e["all_times"] = [t for errs in e["times"].values() for t in errs]
        e["worst_time"] = max(e["all_times"], key=abs)
        rows.append((f"{label}, over {len(v)} runs with c0 perturbed by 0-{len(v) - 1}e-9",
                     f"{e['mean']:.0f} Pa ({100 * (e['mean'] / me - 1):+.1f} %); the runs {', '.join(f'{x:.0f}' for x in v)} Pa "
                     f"({100 * (v.min() / me - 1):+.0f} to {100 * (v.max() / me - 1):+.0f} %); impact times within "
                     f"{100 * abs(e['worst_time']):.1f} %", f"{me:.0f} Pa", "within 30 %",
                     "yes" if abs(e["mean"] / me - 1) < 0.3 else "**no**"))
        return e

    main_runs = ["spheric10"] + [f"spheric10_r{k}" for k in range(1, SPHERIC10_RUNS)]
    main = variant_ensemble(main_runs, "mean of the four peaks (5 ms average)")
    ensemble, ensemble_times, largest = main["means"], main["times"], main["largest"]
    vals, worst_time = main["values"], main["worst_time"]
    times_ok = sum(1 for e in main["all_times"] if abs(e) < 0.05)
    c0 = float(case_entry("sloshing_spheric10.prm", "Sound speed"))
    doubled = variant_ensemble([f"spheric10_c2_r{k}" for k in range(SPHERIC10_C0_DOUBLED_RUNS)],
                               f"the same with c0 doubled ({2 * c0:.1f} m/s)")
    dv, dm = doubled["values"], doubled["mean"]
    # The same runs read as dry where the water fills less than a fraction of the sensor's support
    # (what `Probes/Pressure wet fraction` does in the run, applied to the column sensor_wet).
    wet = {f: variant_ensemble(main_runs, f"the same runs read with `Probes/Pressure wet fraction = {f}` "
                               "(dry where the water fills less than that share of the support outside the walls)",
                               lambda pk, f=f: {"t": pk["t"], "sensor": probe_reading(pk, "sensor", wet_fraction=f)})
           for f in SPHERIC10_WET_FRACTIONS}
    # and read as `Probes/Pressure reading = membrane` reads them: the dry part of the support at
    # the ambient 0, so the fluid's pressure times the wetted fraction, min(sensor_wet, 1)
    membrane = variant_ensemble(main_runs, "the same runs read with `Probes/Pressure reading = membrane` (the dry "
                                "part of the support reads 0: the fluid's pressure times min(sensor_wet, 1))",
                                lambda pk: {"t": pk["t"], "sensor": probe_reading(pk, "sensor", "membrane")})
    # what the membrane reading does to the Zhou dam break's impact (validate_dambreak.py's results)
    try:
        # the dam-break report of the same settings: REPORTS/dambreak (validate_dambreak.py --out)
        # where it is there, else the committed one
        zhou_results = os.path.join(REPORTS, "dambreak", "results.json")
        if not os.path.exists(zhou_results):
            zhou_results = os.path.join(ROOT, "docs", "validation", "dambreak", "results.json")
        zhou_dir = os.path.relpath(os.path.dirname(zhou_results), ROOT)
        with open(zhou_results) as f:
            ze = json.load(f)["zhou_ensemble"]
        zhou_membrane_late = "late: " + " and ".join(
            f"within 5 % in {ze[n]['P1_membrane']['impact_within_5_percent']} of {ze[n]['of']} runs at H/dp = {n} "
            f"(the default reading: {ze[n]['P1_impact_within_5_percent']})" for n in ("50", "100"))
    except (OSError, KeyError, TypeError, ValueError):
        zhou_membrane_late = "late (scripts/validate_dambreak.py --ensemble 8 gives the numbers)"
        zhou_dir = os.path.join("docs", "validation", "dambreak")
    # How wet the sensor is at each of the runs' impact peaks (the 5 ms window's mean of sensor_wet)
    wet_at_peaks = []
    for name in main_runs:
        pk = probes(os.path.join(WORK, name))
        for q in peaks:
            t_sph = largest_near(pk, q["t_exp"])[0]
            m = np.abs(pk["t"] - t_sph) <= 0.0025
            wet_at_peaks.append(float(np.mean(pk["sensor_wet"][m])))
    fig, ax = plt.subplots(figsize=(10, 4))
    ax.plot(te, pe, ".", ms=2, color="0.5", label="experiment (SPHERIC 10)")
    ax.plot(p["t"], p["sensor"], lw=0.7, label="SPH (default reading: the fluid's pressure)")
    ax.plot(p["t"], probe_reading(p, "sensor", "membrane"), lw=0.7, alpha=0.8,
            label="the same run, read as Probes/Pressure reading = membrane")
    for q in peaks:
        ax.plot(q["t_exp"], q["p_exp"], "kv")
        ax.plot(q["t_sph"], q["p_sph"], "r^")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("p [Pa]")
    ax.set_xlim(0, 8)
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(report_dir("sloshing_spheric10"), "pressure.png"), dpi=110)
    write_report("sloshing_spheric10", "SPH SPHERIC benchmark 10 (cases/sloshing_spheric10.prm)",
                 "Roll sloshing, water, low filling (93 mm) in a 0.9 m x 0.508 m tank, roll time series of the "
                 "experiment about the centre of the tank bottom; pressure at the left-wall sensor (z = 93 mm).",
                 rows, "The experimental peaks are the largest pressures in four windows, one per impact on the "
                 "left wall; the SPH peak is the largest within 0.4 s of it. The impact times agree; the SPH "
                 "impact pressures are above the experiment's, by amounts that changed from code version to "
                 "code version (5 ms average): +120 % before stop 12 (one thread), +259 % "
                 "at stop 13 with the splash floor off and +298 % with it on (two threads), +93 % at stop 14 "
                 "(the divergence at walls with the wall's own velocity and shifting at 1/4 strength, "
                 "docs/theory.md), +38 % at stop 15 (consistent shifting at full strength). "
                 f"{len(vals)} runs whose c0 differs by 0 to {len(vals) - 1} parts in 1e9, far below anything physical, give "
                 f"{100 * (vals.min() / me - 1):+.0f} to {100 * (vals.max() / me - 1):+.0f} % (mean "
                 f"{100 * (vals.mean() / me - 1):+.0f} %; {times_ok} of their {len(main['all_times'])} impact times within 5 %, the worst "
                 f"{100 * worst_time:+.1f} %): "
                 f"one run's figure is a draw from that spread, the mean over the runs the fairer measure (median "
                 f"{100 * (np.median(vals) / me - 1):+.0f} %; the largest single peak {largest:.0f} Pa). At stop 20 "
                 "the first four runs gave +38 to +78 % (mean +52 %). Stop 21 caps the shift at its stability "
                 "limit (docs/theory.md, Particle shifting), which acts only in the steps where splash passes "
                 "Ma = 0.28 (6.3 m/s here), and the runs then diverge from those of stop 20 as any perturbed "
                 "runs do: the spread of the peaks, not the cap, sets the figure (stop 21, four runs: +35 to "
                 "+429 %, mean +152 %; stop 22 added eight more). "
                 "A run's impact time is that of its largest reading within 0.4 s of the experiment's peak, so a "
                 "spike elsewhere in that window takes the impact's place: at stop 22, in run r10 a splash hit the "
                 "dry sensor at 3.77 s and read 62 kPa (16 kPa over 5 ms), 0.27 s before the second impact, which "
                 "itself came at 4.039 s (-0.7 %). Such spikes are a limit of the point probe: it extrapolates the "
                 "pressure of whatever fluid lies within the kernel support, however little. Each run writes the "
                 "sensor's wetted fraction, the share of the kernel support outside the walls that the water fills (column "
                 f"`sensor_wet`, `Probes/Write wetted fraction`; 1 under water, {p['sensor_wet'][0]:.2f} at rest, the sensor being at "
                 f"the still-water level). At the {len(wet_at_peaks)} peaks it is {np.median(wet_at_peaks):.2f} in median, "
                 f"and below 0.1 at {sum(1 for w in wet_at_peaks if w < 0.1)} of them: many peaks are read from splash or the "
                 "jet's thin edge on a sensor the water does not cover. Reading those as dry (`Probes/Pressure wet "
                 "fraction`, applied to the column after the run, as the threshold does in the run; the runs are "
                 "the same) lowers the mean step by step with the threshold: "
                 + ", ".join(f"{100 * (wet[f]['mean'] / me - 1):+.0f} % at {f}" for f in SPHERIC10_WET_FRACTIONS)
                 + f". `Probes/Pressure reading = membrane`, where the dry part of the support reads the ambient 0 as "
                 f"on a sensor membrane, gives {100 * (membrane['mean'] / me - 1):+.0f} % (the runs "
                 f"{100 * (membrane['values'].min() / me - 1):+.0f} to {100 * (membrane['values'].max() / me - 1):+.0f} %), within "
                 f"30 %, but {sum(1 for e in membrane['all_times'] if abs(e) >= 0.05)} of its {len(membrane['all_times'])} "
                 "impact times are more than 5 % off: in those runs a later reading of water that covers the sensor "
                 "is larger than the impact's, whose jet covers it only in part. On the Zhou dam break the same "
                 f"reading puts the sensor-centre impact {zhou_membrane_late} ({zhou_dir}). So the "
                 "verdict on the 30 % turns on how a probe reads a support the water fills in part, and no one "
                 "reading meets every pressure criterion of the two cases: the issue's probe (the default) meets "
                 f"the impact times in most runs ({times_ok} of {len(main['all_times'])} here), not the magnitudes. "
                 f"With c0 doubled to {2 * c0:.1f} m/s ({np.mean(doubled['steps']) / run_info(out)['steps']:.1f} times the steps, "
                 + ("no step capped" if max(doubled["capped"]) == 0 else f"at most {max(doubled['capped'])} steps capped per run")
                 + f") {len(dv)} runs give "
                 f"{100 * (dv.min() / me - 1):+.0f} to {100 * (dv.max() / me - 1):+.0f} % (mean "
                 f"{100 * (dm / me - 1):+.0f} %): "
                 + ("the excess over the experiment does not come from the numerical sound speed, and its "
                    "central value holds. " if dm <= 1.25 * main["mean"] else
                    f"higher than the {len(vals)} runs at c0 (mean {100 * (main['mean'] / me - 1):+.0f} %), "
                    "driven by the largest of them; so few runs do not settle whether the numerical sound "
                    "speed sets the excess. ")
                 + "A floor for all "
                 "splash with lambda < 0.1 gave +961 %, so only collapsing splash (lambda < 0.001) is "
                 "floored (docs/theory.md, Splash). Single-phase weakly compressible SPH "
                 "has no air cushion and its impact rings acoustically at c0 = 22.3 m/s (negative spikes to "
                 f"{float(np.min(p['sensor'])) / 1000:.0f} kPa); dp = 3 mm (31 particles over the filling depth). An earlier run stopped at 5.0 s on "
                 "a splash particle in the lid corner (rho = 274 kg/m^3, 23 m/s): the dummy particles of the "
                 "lid took the density of a negative extrapolated pressure and drained the fluid's through the "
                 "delta-SPH diffusion; the wall density now follows the pushing pressure max(p_w, 0) "
                 "(sph/delta_sph.cc). Figure: `pressure.png`.",
                 {"peaks": peaks, "cost": cost(out),
                  "ensemble_mean_peak_5ms": {k: float(v) for k, v in ensemble.items()},
                  "ensemble_impact_time_errors": ensemble_times,
                  "c0_doubled_mean_peak_5ms": doubled["means"], "c0_doubled_impact_time_errors": doubled["times"],
                  "wet_fraction_mean_peak_5ms": {str(f): e["means"] for f, e in wet.items()},
                  "wet_fraction_impact_time_errors": {str(f): e["times"] for f, e in wet.items()},
                  "membrane_mean_peak_5ms": membrane["means"],
                  "membrane_impact_time_errors": membrane["times"],
                  "sensor_wet_at_the_peaks": wet_at_peaks})


def piston_transfer(kh):
    return 2 * (np.cosh(2 * kh) - 1) / (np.sinh(2 * kh) + 2 * kh)


def wavenumber(omega, d):
    k = omega * omega / G
    for _ in range(100):
        f = G * k * np.tanh(k * d) - omega ** 2
        df = G * np.tanh(k * d) + G * k * d / np.cosh(k * d) ** 2
        k -= f / df
    return k


def harmonic(t, y, omega, t0, t1):
    """Amplitude and phase of the component at omega by least squares over an integer number of periods."""
    T = 2 * np.pi / omega
    t1 = t0 + np.floor((t1 - t0) / T) * T
    m = (t >= t0) & (t <= t1)
    A = np.column_stack([np.cos(omega * t[m]), np.sin(omega * t[m]), np.ones(m.sum())])
    c, *_ = np.linalg.lstsq(A, y[m], rcond=None)
    return complex(c[0], -c[1])  # y = Re(C e^{i omega t})


def flume(build, threads):
    out = run(build, "flume_25", threads)
    p = probes(out)
    pr = params(out)
    S, omega, d = float(pr["Wavemaker"]["Stroke"]), float(pr["Wavemaker"]["Angular frequency"]), 1.0
    x0 = float(pr["Wavemaker"]["Position"])
    k = wavenumber(omega, d)
    Lw, c_lin = 2 * np.pi / k, omega / k
    H_lin = piston_transfer(k * d) * S
    t0, t1 = 18.0, 30.0
    rows, res = [], {"cost": cost(out)}
    comps = {}
    for g in ("G2L", "G2.5L", "G3L", "R1", "R2"):
        comps[g] = harmonic(p["t"], p[g] - d, omega, t0, t1)
    for g in ("G2L", "G2.5L", "G3L"):
        # wave height: mean crest-to-trough height of the zero up-crossing waves in the window
        t, e = p["t"], elevation(p, g)
        m = (t >= t0) & (t <= t1)
        up = zero_up_crossings(t[m], e[m] - e[m].mean())
        heights = [float(e[(t >= a) & (t < b)].max() - e[(t >= a) & (t < b)].min()) for a, b in zip(up[:-1], up[1:])]
        H = float(np.mean(heights))
        H1 = 2 * abs(comps[g])
        rows.append((f"wave height at {g} (x - x0 = {float(g[1:-1]) if g != 'G2.5L' else 2.5} L; mean of "
                     f"{len(heights)} zero up-crossing waves)", f"{H:.4f} m ({100 * (H / H_lin - 1):+.1f} %)",
                     f"{H_lin:.4f} m (H/S = {H_lin / S:.3f})", "within 5 %", "yes" if abs(H / H_lin - 1) < 0.05 else "**no**"))
        rows.append((f"first-harmonic height 2 a_1 at {g}", f"{H1:.4f} m ({100 * (H1 / H_lin - 1):+.1f} %)",
                     "linear transfer function", "reported", "-"))
        res[g] = {"H": H, "H_first_harmonic": H1, "H_linear": H_lin, "heights": heights}
    xg = {"G2L": 10.82, "G3L": 16.08}
    dphi = np.angle(comps["G2L"]) - np.angle(comps["G3L"])
    dx = xg["G3L"] - xg["G2L"]
    # unwrap: the phase lag over dx is k dx + 2 pi n; pick n closest to linear theory
    n = np.round((k * dx - dphi) / (2 * np.pi))
    kk = (dphi + 2 * np.pi * n) / dx
    c = omega / kk
    rows.append(("phase speed G2L-G3L", f"{c:.4f} m/s ({100 * (c / c_lin - 1):+.1f} %)", f"{c_lin:.4f} m/s (linear)",
                 "within 3 %", "yes" if abs(c / c_lin - 1) < 0.03 else "**no**"))
    # Goda & Suzuki (1976): eta_j = Re[(a_I e^{-i k x_j} + a_R e^{i k x_j}) e^{i omega t}]
    x1, x2 = 11.0, 12.3
    A1, A2 = comps["R1"], comps["R2"]
    M = np.array([[np.exp(-1j * k * x1), np.exp(1j * k * x1)], [np.exp(-1j * k * x2), np.exp(1j * k * x2)]])
    aI, aR = np.linalg.solve(M, np.array([A1, A2]))
    Kr = abs(aR) / abs(aI)
    rows.append(("reflection coefficient (Goda & Suzuki, gauges 11.0 / 12.3 m)", f"K_r = {100 * Kr:.1f} %", "-",
                 "below 10 %", "yes" if Kr < 0.10 else "**no**"))
    res.update({"phase_speed": c, "phase_speed_linear": c_lin, "Kr": Kr, "incident_H": 2 * abs(aI),
                "wavelength": Lw})
    # depth/dp = 50: the same heights (numerical damping of the wave along the flume)
    try:
        p50 = probes(run(build, "flume_50", threads))
        for g in ("G2L", "G2.5L", "G3L"):
            t, e = p50["t"], elevation(p50, g)
            m = (t >= t0) & (t <= t1)
            up = zero_up_crossings(t[m], e[m] - e[m].mean())
            H = float(np.mean([e[(t >= a) & (t < b)].max() - e[(t >= a) & (t < b)].min()
                               for a, b in zip(up[:-1], up[1:])]))
            rows.append((f"wave height at {g}, depth/dp = 50", f"{H:.4f} m ({100 * (H / H_lin - 1):+.1f} %)",
                         f"{H_lin:.4f} m", "within 5 %", "yes" if abs(H / H_lin - 1) < 0.05 else "**no**"))
            res[g]["H_50"] = H
        res["cost_50"] = cost(os.path.join(WORK, "flume_50"))
    except MissingRun:
        pass
    # The FNPT tank with its gauges at the same distances from the paddle (its paddle is imposed at
    # the mean position, x = 0).
    fo = probes(run(build, "fnpt_flume_at_sph_gauges", threads))
    for g in ("G2L", "G2.5L", "G3L"):
        tf, ef = fo["t"], fo[g]
        mf = (tf >= t0) & (tf <= t1)
        upf = zero_up_crossings(tf[mf], ef[mf] - ef[mf].mean())
        Hf = float(np.mean([ef[(tf >= a) & (tf < b)].max() - ef[(tf >= a) & (tf < b)].min()
                            for a, b in zip(upf[:-1], upf[1:])]))
        rows.append((f"FNPT wave height at the distance of {g}", f"{Hf:.4f} m; SPH/FNPT = {res[g]['H'] / Hf:.3f}",
                     f"{H_lin:.4f} m linear", "cross-validation", "-"))
        res[g]["H_fnpt"] = Hf
    fig, ax = plt.subplots(figsize=(10, 4))
    for g in ("G2L", "G3L"):
        ax.plot(p["t"], p[g] - d, lw=0.8, label=f"SPH {g}")
        ax.plot(fo["t"], fo[g], ":", lw=1, label=f"FNPT, same distance from the paddle as {g}")
    ax.axhline(H_lin / 2, color="k", ls=":", lw=0.8, label="linear H/2")
    ax.axhline(-H_lin / 2, color="k", ls=":", lw=0.8)
    ax.axvspan(t0, t1, color="0.9")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("eta [m]")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(report_dir("wave_flume_regular"), "gauges.png"), dpi=110)
    write_report("wave_flume_regular", "SPH regular-wave piston flume (cases/wave_flume_regular.prm)",
                 f"Depth 1 m, piston stroke {S} m, omega = {omega} rad/s (seed §3.15; kh = {k * d:.3f}, "
                 f"wavelength {Lw:.3f} m), paddle face at x = {x0} m, damping zone 16.4-24.3 m; "
                 f"depth/dp = {d / float(pr['SPH']['Particle spacing']):.0f}. First harmonic fitted over "
                 f"{t0}-{t1} s.", rows, decay_note(res) + "At the "
                 "full stroke the wave is moderately nonlinear (kA = 0.14), so its first harmonic is "
                 f"{100 * (1 - res['G2L']['H_first_harmonic'] / res['G2L']['H']):.0f} % below the crest-to-trough "
                 "height at G2L. The FNPT tank (docs/validation/fnpt_flume_regular) gives the "
                 "first harmonic 6 % below linear at 12 m with the paddle at its mean position. "
                 "Figure: `gauges.png` (grey: analysis window).", res)


def decay_note(res):
    """How the wave height changes along the flume from G2L to G3L (one wavelength), per resolution."""
    parts = []
    for key, label in (("H", "25"), ("H_50", "50")):
        if key in res["G2L"] and key in res["G3L"]:
            parts.append(f"{100 * (res['G3L'][key] / res['G2L'][key] - 1):+.1f} % at depth/dp = {label}")
    if not parts:
        return ""
    return ("From G2L to G3L (one wavelength) the height changes by " + ", ".join(parts) +
            " (SPH's numerical damping along the flume, seed §3.15, and the partial standing pattern of the "
            "reflected wave). ")


def solitary(build, threads):
    rows, res = [], {}
    d = 0.5
    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    eps_list, R_list, eps_first, R_first = [], [], [], []
    eps_50, R_50 = [], []
    for name in ("solitary_01", "solitary_02", "solitary_03", "solitary_01_50", "solitary_02_50", "solitary_03_50",
                 "solitary_01_first", "solitary_02_first", "solitary_03_first", "solitary_02_50_first"):
        out = run(build, name, threads)
        first = name.endswith("_first")
        p = probes(out)
        Ht = float(params(out)["Wavemaker"]["Wave height"])
        ndp = d / float(params(out)["SPH"]["Particle spacing"])
        t = p["t"]
        crest = {}
        for g in ("G1", "G2"):
            # first crest only: before the reflected wave comes back. Gauges are zeroed on their
            # still-water reading at t = 0 (the weakly compressible column sits 2.5 mm below d).
            # The first hump above half the target height: the reflected wave can be the higher.
            e = elevation(p, g)
            above = e > 0.5 * Ht
            i0 = int(np.argmax(above))
            i1 = i0 + int(np.argmax(~above[i0:])) if not above[i0:].all() else len(e)
            i = i0 + int(np.argmax(e[i0:i1]))
            tm, ym = local_maxima(t[i - 3:i + 4], e[i - 3:i + 4])
            crest[g] = (float(tm[0]), float(ym[0])) if len(tm) else (float(t[i]), float(e[i]))
        c = 2.0 / (crest["G2"][0] - crest["G1"][0])
        Hm = 0.5 * (crest["G1"][1] + crest["G2"][1])
        c_th = np.sqrt(G * (d + Hm))
        eps = Hm / d
        # run-up above the still-water reading of the same gauge (the highest particle centre sits
        # dp/2 plus the compression below the surface at rest)
        R = float(np.nanmax(p["wall"]) - p["wall"][0])  # nan: no fluid at the wall
        R_th = d * (2 * eps + eps ** 2 / 2 + 0.75 * eps ** 3)
        et = Ht / d
        R_th_target = d * (2 * et + et ** 2 / 2 + 0.75 * et ** 3)
        et_label = f"{et:.1f}, depth/dp = {ndp:.0f}" + (", first-order paddle" if first else "")
        rows.append((f"H/d = {et_label}: incident height (G1, G2)", f"{Hm / d:.3f} d", f"target {et:.3f} d", "reported", "-"))
        rows.append((f"H/d = {et_label}: celerity G1-G2", f"{c:.4f} m/s ({100 * (c / c_th - 1):+.1f} %)",
                     f"sqrt(g(d+H)) = {c_th:.4f} m/s (measured H)", "within 2 %", "yes" if abs(c / c_th - 1) < 0.02 else "**no**"))
        rows.append((f"H/d = {et_label}: maximum run-up R/d", f"{R / d:.4f} ({100 * (R / R_th - 1):+.1f} %)",
                     f"Su & Mirie {R_th / d:.4f} (measured H; target H: {R_th_target / d:.4f})", "within 5 %",
                     "yes" if abs(R / R_th - 1) < 0.05 else "**no**"))
        res[name] = {"H_target": Ht, "H_measured": Hm, "celerity": c, "celerity_theory": c_th, "runup": R,
                     "runup_su_mirie": R_th, "runup_su_mirie_target": R_th_target, "cost": cost(out)}
        if first:
            if "_50" not in name:
                eps_first.append(eps)
                R_first.append(R / d)
            continue
        ax[0].plot(t, p["G2"] - p["G2"][0], lw=0.8, label=f"G2, H/d = {et_label}")
        if "_50" not in name:
            eps_list.append(eps)
            R_list.append(R / d)
        else:
            eps_50.append(eps)
            R_50.append(R / d)
    e = np.linspace(0, 0.35, 50)
    ax[1].plot(e, 2 * e + e ** 2 / 2 + 0.75 * e ** 3, "k-", label="Su & Mirie (1980)")
    ax[1].plot(eps_list, R_list, "ro", label="SPH, depth/dp = 25 (third-order paddle)")
    ax[1].plot(eps_first, R_first, "gx", label="SPH, depth/dp = 25, first-order paddle")
    ax[1].plot(eps_50, R_50, "bs", label="SPH, depth/dp = 50 (third-order paddle)")
    ax[1].set_xlabel("H/d (incident, measured)")
    ax[1].set_ylabel("R/d")
    ax[1].legend()
    ax[0].set_xlabel("t [s]")
    ax[0].set_ylabel("eta [m]")
    ax[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(report_dir("solitary_wall"), "runup.png"), dpi=110)
    write_report("solitary_wall", "SPH solitary-wave run-up on a vertical wall (cases/solitary_wall.prm)",
                 "Goring piston paddle (seed eqs. 4.5-4.6) following the third-order (Grimshaw 1971) solitary "
                 "wave (the first-order sech^2 target for comparison), depth 0.5 m, wall at 14 m, depth/dp = 25 "
                 "and 50; gauges at "
                 "7 and 9 m; run-up = highest fluid particle within 2 dp of the wall, above its reading at "
                 "rest.", rows,
                 "Figure: `runup.png`.", res)


def costs_table():
    """Markdown table of the cost of every finished validation run (for docs/performance.md)."""
    lines = ["| run | case | fluid + wall particles | steps | wall s | threads | particle-steps/s | "
             "wall motion + damping | probes |", "|---|---|---|---|---|---|---|---|---|"]
    for name, (case, sets) in RUNS.items():
        out = os.path.join(WORK, name)
        if not os.path.exists(os.path.join(out, "run.json")):
            continue
        i = run_info(out)
        if "steps" not in i or i.get("solver") != "sph":
            continue  # still running, or an FNPT run
        ts = i.get("time_shares", {})
        share = lambda k: f"{100 * ts[k]:.1f} %" if k in ts else "-"  # noqa: E731
        lines.append(f"| {name} | {case} {' '.join(sets)} | {i['particles']['fluid']} + {i['particles']['wall']} | "
                     f"{i['steps']} | {i['wall_seconds']:.0f} | {i['threads']} | {i['particle_steps_per_second'] / 1e6:.2f} M | "
                     f"{share('wall_motion_and_damping')} | {share('probes')} |" + ("" if i["status"] == "ok" else f" ({i['status']})"))
    return "\n".join(lines)


CASES = {"standing_wave": standing, "sloshing_linear": sloshing, "sloshing_resonant": resonant_and_random,
         "sloshing_spheric10": spheric10, "wave_flume_regular": flume, "solitary_wall": solitary}


def main():
    global WORK, REPORTS, EXTRA_SETS
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--only", default=",".join(CASES))
    ap.add_argument("--analyse-only", action="store_true", help="only analyse finished runs")
    ap.add_argument("--costs", action="store_true", help="print the cost table of the finished runs")
    ap.add_argument("--set", action="append", default=[], metavar="ENTRY=VALUE",
                    help="a case entry for every SPH run (e.g. 'SPH/Time stepping/CFL=0.9')")
    ap.add_argument("--work", default=WORK, help="folder of the runs")
    ap.add_argument("--reports", default=REPORTS, help="folder of the reports (sph_<case>/ in it)")
    a = ap.parse_args()
    if a.set and (os.path.abspath(a.work) == os.path.abspath(WORK) or os.path.abspath(a.reports) == os.path.abspath(REPORTS)):
        # the finished runs of the default folder would be reused as if they had the setting, and
        # the committed reports overwritten
        print("validate_sph_motion.py: --set needs a --work and a --reports of its own (not the defaults)", file=sys.stderr)
        sys.exit(2)
    WORK, REPORTS, EXTRA_SETS = os.path.abspath(a.work), os.path.abspath(a.reports), list(a.set)
    if a.costs:
        print(costs_table())
        return
    global ANALYSE_ONLY
    ANALYSE_ONLY = a.analyse_only
    os.makedirs(WORK, exist_ok=True)
    unknown = [c for c in a.only.split(",") if c not in CASES]
    if unknown:
        ap.error(f"--only {','.join(unknown)}: no such case; allowed: {', '.join(CASES)}")
    for c in a.only.split(","):
        print("==", c, flush=True)
        try:
            CASES[c](a.build, a.threads)
        except MissingRun as e:
            print(f"   skipped: run {e} has not finished")


if __name__ == "__main__":
    main()
