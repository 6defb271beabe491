#!/usr/bin/python3
"""Plot the probes of a hyflume run (probes.csv) against the reference data of its case.

usage: plot_probes.py RUN_DIR [--out DIR]

Writes RUN_DIR/pictures/probes.png (every named probe against time), energy.png (mass and energy
budget) and, for the bundled validation cases, comparison figures with the reference data from
../shared/refdata: dambreak_zhou -> pressure_P1_P2.png; dambreak_martin_moyce -> surge_front.png.
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from refdata import probes, refdata, run_info  # noqa: E402

BUILTIN = ("mass", "kinetic_energy", "potential_energy", "internal_energy", "max_speed")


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
    ap.add_argument("--out", default="")
    a = ap.parse_args()
    d = probes(a.run_dir)
    info = run_info(a.run_dir)
    out = a.out or os.path.join(a.run_dir, "pictures")
    os.makedirs(out, exist_ok=True)
    # a pressure probe's wetted fraction (Probes/Write wetted fraction) goes on its probe's panel
    named = [c for c in d if c != "t" and c not in BUILTIN and not (c.endswith("_wet") and c[:-4] in d)]
    if named:
        fig, axes = plt.subplots(len(named), 1, figsize=(9, 2.2 * len(named)), sharex=True, squeeze=False)
        for ax, c in zip(axes[:, 0], named):
            ax.plot(d["t"], d[c], lw=0.8)
            ax.set_ylabel(c)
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
    fig, ax = plt.subplots(figsize=(8, 4))
    e0 = d["kinetic_energy"][0] + d["potential_energy"][0] + d["internal_energy"][0]
    for c in ("kinetic_energy", "potential_energy", "internal_energy"):
        ax.plot(d["t"], d[c] - (d[c][0] if c == "potential_energy" else 0), label=c + (" - initial" if c == "potential_energy" else ""))
    ax.plot(d["t"], d["kinetic_energy"] + d["potential_energy"] + d["internal_energy"] - e0, "k", label="total - initial")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("energy per unit width [J/m]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "energy.png"), dpi=110)
    plt.close(fig)
    case = info.get("case", "")
    if case.startswith("dambreak_zhou"):
        plot_zhou(d, info, out)
    if case.startswith("dambreak_martin_moyce"):
        plot_martin_moyce(d, info, out)
    print(f"wrote probe plots to {out}")


if __name__ == "__main__":
    main()
