#!/usr/bin/python3
"""Amplitude spectrum of probe signals of a run (issue 3, §3): one-sided amplitude spectrum of each
named column of probes.csv over a time window (mean removed, Hann window, amplitude-corrected), as
a PNG and a CSV (omega [rad/s], one column per probe [unit of the probe]).

usage: spectrum.py RUN_DIR COLUMN [COLUMN ...] [--from T0] [--to T1] [--out PREFIX]
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from refdata import fail, probes, warn, writable_folder  # noqa: E402

import numpy as np  # noqa: E402
import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def amplitude_spectrum(t, y, t0=None, t1=None, dt=None):
    """(omega, amplitude) of y(t) resampled uniformly on [t0, t1] (every `dt`, default the median
    row interval): a sinusoid of amplitude A gives a peak of height A (Hann window, coherent gain
    corrected). The FFT is zero-padded to eight times the window, so that the peak of a sinusoid
    between two bins of the window is read within 0.3 % of A (without padding, the Hann window
    reads it up to 15 % low). NaN samples (a dry gauge) are left out and the signal interpolated
    over them; fewer than 8 finite samples in the window raise ValueError."""
    m = np.isfinite(y) & (t >= (t0 if t0 is not None else t[0])) & (t <= (t1 if t1 is not None else t[-1]))
    tt, yy = t[m], y[m]
    if len(tt) < 8:
        raise ValueError(f"{len(tt)} finite samples in the window")
    dt = dt if dt else float(np.median(np.diff(tt)))
    tu = np.arange(tt[0], tt[-1], dt)
    yu = np.interp(tu, tt, yy)
    w = np.hanning(len(yu))
    n = 8 * len(yu)
    amp = 2 * np.abs(np.fft.rfft((yu - yu.mean()) * w, n)) / w.sum()
    return 2 * np.pi * np.fft.rfftfreq(n, dt), amp


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run")
    ap.add_argument("columns", nargs="+")
    ap.add_argument("--from", dest="t0", type=float)
    ap.add_argument("--to", dest="t1", type=float)
    ap.add_argument("--out", help="output prefix (default RUN_DIR/spectrum)")
    a = ap.parse_args()
    for name, v in (("--from", a.t0), ("--to", a.t1)):
        if v is not None and not np.isfinite(v):
            fail(f"{name} {v}; allowed: a time in s")
    if a.t0 is not None and a.t1 is not None and not a.t1 > a.t0:
        fail(f"--from {a.t0:g} s is not before --to {a.t1:g} s")
    p = probes(a.run)
    missing = [c for c in a.columns if c not in p]
    if missing:
        fail(f"{a.run}/probes.csv has no column {', '.join(missing)}; allowed: {', '.join(k for k in p if k != 't')}")
    t = p["t"]
    span = f"the run's probes span {t[0]:g} to {t[-1]:g} s"
    t0 = a.t0 if a.t0 is not None else t[0]
    t1 = a.t1 if a.t1 is not None else t[-1]
    prefix = a.out or os.path.join(a.run, "spectrum")
    writable_folder(os.path.dirname(os.path.abspath(prefix)))
    # Every column on one frequency grid: the same window and row interval for all (a column's
    # NaN samples are interpolated over), so that the CSV has one omega column.
    dt = float(np.median(np.diff(t[(t >= t0) & (t <= t1)]))) if np.count_nonzero((t >= t0) & (t <= t1)) > 1 else None
    spectra = {}
    for c in a.columns:
        y = p[c]
        inside = (t >= t0) & (t <= t1)
        finite = np.isfinite(y) & inside
        if np.count_nonzero(finite) < 8:
            fail(f"column {c} has {np.count_nonzero(finite)} finite samples in [{t0:g}, {t1:g}] s ({span}; nan: a dry "
                 "gauge); allowed: a window with at least 8")
        if np.count_nonzero(finite) < np.count_nonzero(inside):
            warn(f"column {c}: {np.count_nonzero(inside) - np.count_nonzero(finite)} nan samples (dry) in the window, "
                 "interpolated over")
        # the window's ends, not the column's first and last finite samples: one grid for all
        yy = np.interp(t[inside], t[finite], y[finite])
        spectra[c] = amplitude_spectrum(t[inside], yy, t0, t1, dt)
    omega = spectra[a.columns[0]][0]
    fig, ax = plt.subplots(figsize=(8, 4))
    for c in a.columns:
        ax.semilogy(spectra[c][0], spectra[c][1], lw=1, label=c)
    ax.set_xlabel("omega [rad/s]")
    ax.set_ylabel("amplitude [unit of the column]")
    ax.set_title(f"window {t0:g} to {t1:g} s", fontsize=9)
    ax.legend()
    fig.tight_layout()
    fig.savefig(prefix + ".png", dpi=110)
    np.savetxt(prefix + ".csv", np.column_stack([omega] + [spectra[c][1] for c in a.columns]), delimiter=",",
               header=f"# window {t0:g} to {t1:g} s\nomega," + ",".join(a.columns), comments="")
    print(f"wrote {prefix}.png and {prefix}.csv")


if __name__ == "__main__":
    main()
