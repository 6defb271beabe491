#!/usr/bin/python3
"""Render hyflume snapshots to PNG: SPH particles (fluid coloured by the field, walls in grey) or
the FNPT mesh (filled colour plot of the field on the moving mesh).

usage: render_snapshots.py RUN_DIR [--every N] [--times t1,t2,...] [--out DIR]
                                   [--box xmin,xmax,zmin,zmax] [--pmax MAX]
                                   [--field pressure|speed|phi] [--no-series]

Reads RUN_DIR/snapshots/particles_*.h5 (SPH) or RUN_DIR/snapshots/fnpt_*.h5 (FNPT); a folder
holding both is read as the solver named by run.json (parameters -> Case -> Solver) or, without
it, as the kind with the newer files. Fields: pressure [kPa] (default), speed |u| [m/s], and for
FNPT runs phi (the velocity potential) [m^2/s].

Writes RUN_DIR/pictures/snapshot_<time>.png (or into --out) for every --every-th snapshot and,
with --times, one panel figure RUN_DIR/pictures/snapshots.png with the snapshots nearest to the
requested instants (a warning names the time taken where none lies within half a snapshot
interval). With a --field other than pressure the field is part of the names:
snapshot_<field>_<time>.png and snapshots_<field>.png, so they do not overwrite the pressure
pictures. FNPT panels are drawn to scale unless the drawn region is more than 4 times wider than
high; then the vertical scale is stretched (the z axis label says so).
"""
import argparse
import glob
import json
import os
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.tri as mtri  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from refdata import fail, warn, writable_folder  # noqa: E402

PATTERNS = {"sph": "particles_*.h5", "fnpt": "fnpt_*.h5"}
FNPT_EQUAL_ASPECT_MAX = 4.0  # width / height of the drawn region up to which FNPT plots are to scale


def read_time(h):
    return float(np.ravel(h.attrs["time"])[0])


def snapshot_time(path):
    with h5py.File(path, "r") as h:
        return read_time(h)


def load(path, kind="sph"):
    with h5py.File(path, "r") as h:
        if kind == "fnpt":
            d = {k: h[k][()] for k in ("nodes", "cells", "phi", "velocity", "pressure")}
            for k in ("phi", "pressure"):
                d[k] = np.ravel(d[k])
        else:
            d = {k: h[k][()] for k in ("position", "velocity", "pressure", "density", "kind")}
        d["time"] = read_time(h)
    return d


def field_values(d, field):
    """The values to colour by, the colour bar label, the colour map and the lower limit rule."""
    if field == "speed":
        v = d["velocity"]
        # SPH and FNPT snapshots store (u, w, 0) per particle or node
        return np.hypot(v[:, 0], v[:, 1]), "speed [m/s]", "viridis"
    if field == "phi":
        return d["phi"], r"$\phi$ [m$^2$/s]", "coolwarm"
    return d["pressure"] / 1e3, "pressure [kPa]", "jet"


def colour_limits(val, field, vmax):
    if field == "speed":
        vmin = 0
    elif field == "phi":
        vmin = -vmax if vmax else np.percentile(val, 0.5)
    else:
        vmin = min(0.0, np.percentile(val, 1))
    return vmin, (vmax if vmax else np.percentile(val, 99.5))


def draw(ax, d, field, vmax, box, marker_size):
    fluid = d["kind"] == 0
    x, z = d["position"][:, 0], d["position"][:, 1]
    ax.scatter(x[~fluid], z[~fluid], s=marker_size, c="0.6", marker="s", linewidths=0)
    val, label, cmap = field_values(d, field)
    vmin, vmax = colour_limits(val[fluid], field, vmax)
    sc = ax.scatter(x[fluid], z[fluid], s=marker_size, c=val[fluid], cmap=cmap, vmin=vmin,
                    vmax=vmax, linewidths=0)
    ax.set_aspect("equal")
    if box:
        ax.set_xlim(box[0], box[1])
        ax.set_ylim(box[2], box[3])
    ax.set_title(f"t = {d['time']:.3f} s")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("z [m]")
    return sc, label


def draw_fnpt(ax, d, field, vmax, box, marker_size=None):
    """Filled colour plot of the nodal field on the mesh, each quadrilateral split into two
    triangles (the nodes of a cell are stored counter-clockwise)."""
    x, z = d["nodes"][:, 0], d["nodes"][:, 1]
    q = d["cells"].astype(np.int64)
    tri = mtri.Triangulation(x, z, np.vstack([q[:, [0, 1, 2]], q[:, [0, 2, 3]]]))
    val, label, cmap = field_values(d, field)
    vmin, vmax = colour_limits(val, field, vmax)
    if not vmax > vmin:  # a uniform field (the still tank at t = 0)
        vmin, vmax = vmin - 0.5, vmin + 0.5
    sc = ax.tripcolor(tri, val, shading="gouraud", cmap=cmap, vmin=vmin, vmax=vmax)
    x0, x1, z0, z1 = box if box else (x.min(), x.max(), z.min(), z.max())
    if box:
        ax.set_xlim(box[0], box[1])
        ax.set_ylim(box[2], box[3])
    to_scale = (x1 - x0) <= FNPT_EQUAL_ASPECT_MAX * max(z1 - z0, 1e-12)
    if to_scale:
        ax.set_aspect("equal")
    ax.set_title(f"t = {d['time']:.3f} s")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("z [m]" if to_scale else "z [m] (vertical scale stretched)")
    return sc, label


def parse_box(text):
    msg = f"expects xmin,xmax,zmin,zmax (four numbers, xmin < xmax, zmin < zmax), got '{text}'"
    try:
        box = [float(v) for v in text.split(",")]
    except ValueError:
        raise argparse.ArgumentTypeError(msg)
    if len(box) != 4 or not all(np.isfinite(box)) or not (box[0] < box[1] and box[2] < box[3]):
        raise argparse.ArgumentTypeError(msg)
    return box


def parse_times(text):
    if not text.strip():
        return []
    try:
        want = [float(t) for t in text.split(",")]
    except ValueError:
        raise argparse.ArgumentTypeError(f"expects comma-separated times in s, got '{text}'")
    if not all(np.isfinite(want)):
        raise argparse.ArgumentTypeError(f"expects finite times in s, got '{text}'")
    return want


def positive_int(text):
    try:
        n = int(text)
    except ValueError:
        n = 0
    if n < 1:
        raise argparse.ArgumentTypeError(f"expects a whole number >= 1, got '{text}'")
    return n


def run_solver(run_dir):
    """The solver named by run.json (parameters -> Case -> Solver), or None."""
    try:
        with open(os.path.join(run_dir, "run.json")) as f:
            s = json.load(f)["parameters"]["Case"]["Solver"]
        return s.strip().lower() if isinstance(s, str) else None
    except (OSError, ValueError, KeyError, TypeError):
        return None


def find_snapshots(run_dir):
    """The kind ('sph' or 'fnpt') and the sorted snapshot files of the run folder."""
    found = {k: sorted(glob.glob(os.path.join(run_dir, "snapshots", p))) for k, p in PATTERNS.items()}
    kinds = [k for k in PATTERNS if found[k]]
    if not kinds:
        fail(f"no snapshots in {os.path.join(run_dir, 'snapshots')} "
             "(neither particles_*.h5 nor fnpt_*.h5)")
    if len(kinds) == 1:
        return kinds[0], found[kinds[0]]
    solver = run_solver(run_dir)
    if solver in found:
        why = "the solver named by run.json"
    else:
        solver = max(kinds, key=lambda k: max(os.path.getmtime(f) for f in found[k]))
        why = "the newer files"
    warn(f"{run_dir}/snapshots holds both SPH and FNPT snapshots; rendering the {solver.upper()} "
         f"ones ({why})")
    return solver, found[solver]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run_dir")
    ap.add_argument("--every", type=positive_int, default=1, metavar="N", help="render every N-th snapshot")
    ap.add_argument("--times", type=parse_times, default=None, metavar="T1,T2,...",
                    help="comma-separated times for a panel figure (the nearest snapshots)")
    ap.add_argument("--out", default="", metavar="DIR", help="output folder (default RUN_DIR/pictures)")
    ap.add_argument("--box", type=parse_box, default=None, metavar="XMIN,XMAX,ZMIN,ZMAX", help="xmin,xmax,zmin,zmax [m]")
    ap.add_argument("--pmax", type=float, default=0.0, metavar="MAX",
                    help="colour scale maximum [kPa, m/s or m^2/s; for phi the scale is -MAX..MAX]")
    ap.add_argument("--field", default="pressure", choices=["pressure", "speed", "phi"],
                    help="pressure (default), speed, or phi (FNPT runs only)")
    ap.add_argument("--no-series", action="store_true", help="only the panel figure")
    a = ap.parse_args()
    if not os.path.isdir(a.run_dir):
        fail(f"no run folder '{a.run_dir}'")
    if not (np.isfinite(a.pmax) and a.pmax >= 0):
        fail(f"--pmax {a.pmax}; allowed: a positive maximum of the colour scale, or 0 (from the data)")
    if a.no_series and not a.times:
        fail("--no-series leaves only the panel figure, which needs --times")
    kind, files = find_snapshots(a.run_dir)
    # A snapshot that cannot be read (a run killed while writing it) is left out, with a warning.
    readable = []
    for f in files:
        try:
            snapshot_time(f)
            readable.append(f)
        except (OSError, KeyError, ValueError) as e:
            warn(f"cannot read {f} ({e}): left out")
    if not readable:
        fail(f"none of the {len(files)} snapshots in {os.path.join(a.run_dir, 'snapshots')} can be read")
    files = readable
    if a.field == "phi" and kind != "fnpt":
        fail("--field phi is for FNPT runs only (SPH snapshots have no velocity potential)")
    box = a.box
    suffix = "" if a.field == "pressure" else f"_{a.field}"
    out = writable_folder(a.out or os.path.join(a.run_dir, "pictures"))
    if kind == "sph":
        first = load(files[0])
        extent = np.ptp(first["position"][:, 0]) if box is None else box[1] - box[0]
        n_across = extent / np.median(np.diff(np.unique(np.round(first["position"][:, 0], 6))))
        ms = max(0.5, (600.0 / max(n_across, 1)) ** 2 * 0.6)
        render = draw
    else:
        ms = 1.0
        render = draw_fnpt
    if not a.no_series:
        for f in files[:: a.every]:
            d = load(f, kind)
            fig, ax = plt.subplots(figsize=(10, 5))
            sc, label = render(ax, d, a.field, a.pmax, box, ms)
            fig.colorbar(sc, ax=ax, label=label, shrink=0.8)
            fig.tight_layout()
            fig.savefig(os.path.join(out, f"snapshot{suffix}_{d['time']:08.4f}.png"), dpi=110)
            plt.close(fig)
    if a.times:
        times = np.array([snapshot_time(f) for f in files])
        tol = 0.5 * np.median(np.diff(times)) if len(times) > 1 else 0.0
        picks = []
        for t in a.times:
            k = int(np.argmin(np.abs(times - t)))
            if abs(times[k] - t) > tol + 1e-9 * max(1.0, abs(t)):
                warn(f"no snapshot at t = {t:g} s (snapshots from {times.min():g} to {times.max():g} s); "
                     f"showing the nearest, t = {times[k]:.4f} s")
            picks.append(files[k])
        cols = 2 if len(picks) > 1 else 1
        rows = (len(picks) + cols - 1) // cols
        fig, axes = plt.subplots(rows, cols, figsize=(7 * cols, 3.4 * rows), squeeze=False,
                                 layout="constrained")
        for ax, f in zip(axes.ravel(), picks):
            sc, label = render(ax, load(f, kind), a.field, a.pmax, box, ms * 0.5)
            fig.colorbar(sc, ax=ax, label=label, shrink=0.8)
        for ax in axes.ravel()[len(picks):]:
            ax.axis("off")
        fig.savefig(os.path.join(out, f"snapshots{suffix}.png"), dpi=110)
        plt.close(fig)
    print(f"wrote pictures to {out}")


if __name__ == "__main__":
    main()
