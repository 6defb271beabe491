#!/usr/bin/python3
"""How far a run's continuity density has drifted from its particle geometry (docs/theory.md,
"Particle shifting" and "Walls").

usage: density_consistency.py RUN_DIR [--snapshot K]

Reads the last (or K-th) particle snapshot of RUN_DIR and compares, for every fluid particle, the
exact kernel density sum_j m_j W_ij over fluid and wall particles (Wendland C2 with the run's h,
masses rho0 dp^2 of the initial lattice) with the density the continuity equation carries. Prints
the median excess of the kernel density below a third of the fluid's initial height and in the
middle third, and the mean height of the fluid (its volume, in effect). Used for the
resonant-sloshing tables of docs/theory.md, e.g.

  build/app/hyflume run cases/sloshing_linear.prm --set "Time/End time=10" \\
      --set "Tank motion/Angular frequency=3.7560" --set "SPH/Particle shifting=true" \\
      --set "Time/Snapshot interval=1" --out runs/resonance
  /usr/bin/python3 scripts/density_consistency.py runs/resonance
"""
import argparse
import glob
import os

import sys

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from refdata import fail, run_info  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run")
    ap.add_argument("--snapshot", type=int, default=-1)
    a = ap.parse_args()
    if not os.path.isfile(os.path.join(a.run, "run.json")):
        fail(f"'{a.run}' holds no run.json; allowed: the output folder of an SPH run")
    info = run_info(a.run)
    if "SPH" not in info.get("parameters", {}):
        fail(f"'{a.run}' is not an SPH run (its solver: {info.get('solver', '?')}); allowed: an SPH run's folder")
    sph = info["parameters"]["SPH"]
    dp = float(sph["Particle spacing"])
    h = float(info["derived"]["smoothing_length"])
    rho0 = float(info["parameters"]["Physics"]["Density"])
    if sph.get("Kernel", "wendland_c2") != "wendland_c2":
        raise SystemExit("density_consistency.py: only the Wendland C2 kernel is implemented here")
    snaps = sorted(glob.glob(os.path.join(a.run, "snapshots", "particles_*.h5")))
    if not snaps:
        fail(f"no particle snapshots in {a.run}/snapshots (set Time/Snapshot interval)")
    if not -len(snaps) <= a.snapshot < len(snaps):
        fail(f"--snapshot {a.snapshot}; allowed: 0 to {len(snaps) - 1}, or negative from the last (-1)")
    with h5py.File(snaps[a.snapshot], "r") as f:
        pos, rho, kind = f["position"][()], f["density"][()], f["kind"][()]
        t = float(f.attrs["time"][0])
    m = rho0 * dp * dp
    a7 = 7.0 / (4.0 * np.pi * h * h)  # Wendland C2 in 2D, support 2h
    fluid = np.where(kind == 0)[0]
    kernel = np.zeros(len(fluid))
    for s in range(0, len(fluid), 400):
        idx = fluid[s:s + 400]
        q = np.sqrt(((pos[idx, None, :] - pos[None, :, :]) ** 2).sum(-1)) / (2 * h)
        W = np.where(q < 1, a7 * (1 - q) ** 4 * (1 + 4 * q), 0.0)
        kernel[s:s + 400] = m * W.sum(1)
    ratio = kernel / rho[fluid]
    z = pos[fluid, 1]
    blocks = info["parameters"]["Geometry"]["Fluid"]["Blocks"]
    depth = max(float(b.split(",")[3]) for b in blocks.split(";") if b.strip())
    low, mid = z < depth / 3, (z > depth / 3) & (z < 2 * depth / 3)
    print(f"{a.run}: t = {t:.2f} s, status {info['status']}, wall crossings put back "
          f"{info.get('wall_reflections')}, spilled {info.get('spilled_particles')}")
    print(f"  kernel density above the continuity density (median): {100 * (np.median(ratio[low]) - 1):.1f} % "
          f"in the lower third, {100 * (np.median(ratio[mid]) - 1):.1f} % in the middle third")
    print(f"  mean height of the fluid: {z.mean():.4f} m (at rest: {depth / 2:.4f} m)")


if __name__ == "__main__":
    main()
