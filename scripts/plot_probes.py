#!/usr/bin/python3
"""Plot the probes of a hyflume run (probes.csv) against the reference data of its case.

usage: plot_probes.py RUN_DIR [--out DIR]

Writes RUN_DIR/pictures/probes.png (every named probe against time), energy.png (mass and energy
budget) and, for the bundled validation cases, comparison figures with the reference data from
../shared/refdata: dambreak_zhou -> pressure_P1_P2.png; dambreak_martin_moyce -> surge_front.png.

FNPT runs (run.json: parameters -> Case -> Solver = fnpt, or a probes.csv without the SPH columns
mass and internal_energy): probes.png holds the gauges, pressure and velocity probes (NAME_u,
NAME_w); energy.png the kinetic, potential and total energy as written; monitor.png the volume,
paddle position, largest slope, crest ratio, sawtooth indicator and smallest Jacobian. The
reference comparisons are for SPH cases and are not drawn for FNPT runs. Energy or monitor
columns that a probes.csv lacks are left out of their figure.
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from refdata import fail, probe_columns, probes, refdata, run_info, warn, writable_folder  # noqa: E402

BUILTIN = ("mass", "kinetic_energy", "potential_energy", "internal_energy", "max_speed", "damping_loss")
# the global columns of an FNPT run's probes.csv (after t, before the gauges and probes)
FNPT_BUILTIN = ("volume", "kinetic_energy", "potential_energy", "paddle_x", "max_slope", "crest_ratio",
                "sawtooth", "min_jacobian")
FNPT_MONITOR = (("volume", "volume"), ("paddle_x", "paddle x [m]"), ("max_slope", "max slope"),
                ("crest_ratio", "crest ratio"), ("sawtooth", "sawtooth"), ("min_jacobian", "min Jacobian"))


def solver_of(info, d):
    """'fnpt' or 'sph': run.json's parameters -> Case -> Solver, else told by the columns."""
    try:
        s = info["parameters"]["Case"]["Solver"].strip().lower()
        if s in ("sph", "fnpt"):
            return s
    except (KeyError, TypeError, AttributeError):
        pass
    if "mass" in d or "internal_energy" in d:
        return "sph"
    return "fnpt" if ("volume" in d or "min_jacobian" in d) else "sph"


def save_energy(fig, ax, out):
    ax.set_xlabel("t [s]")
    ax.set_ylabel("energy per unit width [J/m]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "energy.png"), dpi=110)
    plt.close(fig)


def plot_energy_sph(d, out):
    terms = [c for c in ("kinetic_energy", "potential_energy", "internal_energy") if c in d]
    if not terms:
        warn("probes.csv has no energy columns: no energy.png")
        return
    fig, ax = plt.subplots(figsize=(8, 4))
    e0 = sum(d[c][0] for c in terms)
    for c in terms:
        ax.plot(d["t"], d[c] - (d[c][0] if c == "potential_energy" else 0), label=c + (" - initial" if c == "potential_energy" else ""))
    ax.plot(d["t"], sum(d[c] for c in terms) - e0, "k", label="total - initial")
    if "damping_loss" in d:
        # what the damping zone removed: with it, the total is what a run without loss would keep
        ax.plot(d["t"], -d["damping_loss"], ":", label="- damping_loss (removed by the damping zone)")
        ax.plot(d["t"], sum(d[c] for c in terms) - e0 + d["damping_loss"], "k--", label="total - initial + damping_loss")
    save_energy(fig, ax, out)


def plot_energy_fnpt(d, out):
    terms = [c for c in ("kinetic_energy", "potential_energy") if c in d]
    if not terms:
        warn("probes.csv has no energy columns: no energy.png")
        return
    fig, ax = plt.subplots(figsize=(8, 4))
    for c in terms:
        ax.plot(d["t"], d[c], label=c)
    if len(terms) == 2:
        ax.plot(d["t"], d["kinetic_energy"] + d["potential_energy"], "k", label="total")
    save_energy(fig, ax, out)


def plot_monitor_fnpt(d, out):
    cols = [(c, lab) for c, lab in FNPT_MONITOR if c in d]
    if not cols:
        return
    fig, axes = plt.subplots(len(cols), 1, figsize=(9, 1.6 * len(cols) + 0.6), sharex=True, squeeze=False)
    for ax, (c, lab) in zip(axes[:, 0], cols):
        ax.plot(d["t"], d[c], lw=0.8)
        ax.set_ylabel(lab)
        ax.grid(alpha=0.3)
    axes[-1, 0].set_xlabel("t [s]")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "monitor.png"), dpi=110)
    plt.close(fig)


def fluid_block(info):
    blocks = info["parameters"]["Geometry"]["Fluid"]["Blocks"]
    first = [float(v) for v in blocks.split(";")[0].split(",")]
    return first  # x0, z0, x1, z1


def plot_zhou(d, info, out):
    x0, z0, x1, z1 = fluid_block(info)
    H = z1 - z0
    g = float(info["parameters"]["Physics"]["Gravity"])
    rho = float(info["parameters"]["Physics"]["Density"])
    T = d["t"] * np.sqrt(g / H)
    fig, axes = plt.subplots(2, 1, figsize=(9, 7), sharex=True)
    for ax, name in zip(axes, ("P1", "P2")):
        exp = refdata(f"dambreak_zhou_buchner_pressure_{name}_exp.csv")
        mar = refdata(f"dambreak_marrone2011_pressure_{name}_deltaSPH.csv")
        tm = mar["T_t_sqrt_g_over_H"]
        ax.plot(tm, mar["h320"], color="tab:green", lw=1, label=r"Marrone et al. 2011 $\delta$-SPH, H/dx=320")
        ax.plot(exp[list(exp)[0]], exp[list(exp)[1]], "k.", ms=4, label="experiment (Buchner 2002)")
        if name in d:
            ax.plot(T, d[name] / (rho * g * H), color="tab:blue", lw=0.8, label=f"hyflume {name} (point)")
        # The 90 mm transducer face, and the lowered numerical sensor of Adami et al. (2012) that
        # the SPH references compare on (docs/validation/dambreak).
        for variant, style, what in ((f"{name}_face", "tab:orange", "90 mm face"),
                                     (f"{name}_adami", "tab:red", "sensor of Adami et al. 2012")):
            if variant in d:
                ax.plot(T, d[variant] / (rho * g * H), color=style, lw=0.6, alpha=0.8,
                        label=f"hyflume {variant} ({what})")
        ax.set_ylabel(rf"$p_{{{name[1]}}}/(\rho g H)$")
        ax.set_ylim(-0.5, 2.0 if name == "P1" else 1.0)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="upper left")
    axes[1].set_xlabel(r"$t\sqrt{g/H}$")
    axes[1].set_xlim(0, min(8, T[-1]))
    dp = float(info["parameters"]["SPH"]["Particle spacing"])
    fig.suptitle(f"Zhou dam break, H/dp = {H / dp:.0f}: right-wall pressure")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "pressure_P1_P2.png"), dpi=120)
    plt.close(fig)


def plot_martin_moyce(d, info, out):
    x0, z0, x1, z1 = fluid_block(info)
    a = x1 - x0
    g = float(info["parameters"]["Physics"]["Gravity"])
    fig, ax = plt.subplots(figsize=(7, 5))
    for f, lab, m in (("martin_moyce_1952_surge_front_a2.25in_pysph.csv", "Martin & Moyce, a = 2.25 in", "ks"),
                      ("martin_moyce_1952_surge_front_a1.125in_pysph.csv", "Martin & Moyce, a = 1.125 in", "k^"),
                      ("koshizuka_oka_1996_surge_front_pysph.csv", "Koshizuka & Oka", "ko")):
        r = refdata(f)
        k = list(r)
        ax.plot(r[k[0]], r[k[1]], m, mfc="none", label=lab)
    fronts = [c for c in d if c.startswith("front")]
    for c in fronts:
        ax.plot(d["t"] * np.sqrt(2 * g / a), (d[c] - x0) / a, lw=1.2, label=f"hyflume ({c})")
    ax.set_xlabel(r"$t\sqrt{2g/a}$")
    ax.set_ylabel(r"$x_{front}/a$")
    ax.set_xlim(0, 5)
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out, "surge_front.png"), dpi=120)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run_dir")
    ap.add_argument("--out", default="", metavar="DIR", help="output folder (default RUN_DIR/pictures)")
    a = ap.parse_args()
    if not os.path.isdir(a.run_dir):
        fail(f"no run folder '{a.run_dir}'")
    path = os.path.join(a.run_dir, "probes.csv")
    if not os.path.isfile(path):
        fail(f"no probes.csv in '{a.run_dir}'")
    try:
        d = probes(a.run_dir)
    except IndexError:
        fail(f"{path} is empty")
    except (OSError, ValueError) as e:
        fail(f"cannot read {path}: {e}")
    if "t" not in d:
        fail(f"{path} has no column 't'")
    if len(d["t"]) == 0:
        fail(f"{path} has no rows yet")
    try:
        info = run_info(a.run_dir)
    except (OSError, ValueError) as e:
        warn(f"cannot read run.json ({e}): no reference comparisons")
        info = {}
    solver = solver_of(info, d)
    out = writable_folder(a.out or os.path.join(a.run_dir, "pictures"))
    if info.get("status") == "failed":
        warn(f"the run stopped early ({info.get('message', '')}): the figures show it up to then")
    builtin = FNPT_BUILTIN if solver == "fnpt" else BUILTIN
    # a pressure probe's wetted fraction (Probes/Write wetted fraction) goes on its probe's panel
    named = [c for c in d if c != "t" and c not in builtin and not (c.endswith("_wet") and c[:-4] in d)]
    if named:
        fig, axes = plt.subplots(len(named), 1, figsize=(9, 2.2 * len(named)), sharex=True, squeeze=False)
        units = probe_columns(info.get("parameters", {}).get("Probes", {}))
        for ax, c in zip(axes[:, 0], named):
            ax.plot(d["t"], d[c], lw=0.8)
            ax.set_ylabel(f"{c} [{units[c]}]" if c in units else c)
            ax.grid(alpha=0.3)
            if c + "_wet" in d:
                wet = ax.twinx()
                wet.plot(d["t"], d[c + "_wet"], lw=0.6, color="0.6")
                wet.set_ylim(0, 1.2)
                wet.set_ylabel("wetted", color="0.4", fontsize=8)
        axes[-1, 0].set_xlabel("t [s]")
        fig.tight_layout()
        fig.savefig(os.path.join(out, "probes.png"), dpi=110)
        plt.close(fig)
    if solver == "fnpt":
        plot_energy_fnpt(d, out)
        plot_monitor_fnpt(d, out)
    else:
        plot_energy_sph(d, out)
        case = info.get("case", "")
        for prefix, plot, name in (("dambreak_zhou", plot_zhou, "pressure_P1_P2.png"),
                                   ("dambreak_martin_moyce", plot_martin_moyce, "surge_front.png")):
            if case.startswith(prefix):
                try:
                    plot(d, info, out)
                except (KeyError, IndexError, ValueError, OSError) as e:
                    plt.close("all")
                    warn(f"no {name}: the comparison with the reference data failed ({type(e).__name__}: {e})")
    print(f"wrote probe plots to {out}")


if __name__ == "__main__":
    main()
