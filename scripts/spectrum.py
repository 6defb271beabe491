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
from refdata import probes  # noqa: E402

import numpy as np  # noqa: E402
import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def amplitude_spectrum(t, y, t0=None, t1=None):
    """(omega, amplitude) of y(t) resampled uniformly on [t0, t1]: a sinusoid of amplitude A gives
    a peak of height A (Hann window, coherent gain corrected). The FFT is zero-padded to eight
    times the window, so that the peak of a sinusoid between two bins of the window is read
    within 0.3 % of A (without padding, the Hann window reads it up to 15 % low)."""
    m = np.isfinite(y) & (t >= (t0 if t0 is not None else t[0])) & (t <= (t1 if t1 is not None else t[-1]))
    tt, yy = t[m], y[m]
    if len(tt) < 8:
        raise SystemExit("fewer than 8 samples in the window")
    dt = float(np.median(np.diff(tt)))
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
    p = probes(a.run)
    missing = [c for c in a.columns if c not in p]
    if missing:
        raise SystemExit(f"{a.run}/probes.csv has no column {', '.join(missing)}; it has {', '.join(p)}")
    prefix = a.out or os.path.join(a.run, "spectrum")
    cols, omega = [], None
    fig, ax = plt.subplots(figsize=(8, 4))
    for c in a.columns:
        omega, amp = amplitude_spectrum(p["t"], p[c], a.t0, a.t1)
        cols.append(amp)
        ax.semilogy(omega, amp, lw=1, label=c)
    ax.set_xlabel("omega [rad/s]")
    ax.set_ylabel("amplitude")
    ax.legend()
    fig.tight_layout()
    fig.savefig(prefix + ".png", dpi=110)
    np.savetxt(prefix + ".csv", np.column_stack([omega] + cols), delimiter=",",
               header="omega," + ",".join(a.columns), comments="")
    print(f"wrote {prefix}.png and {prefix}.csv")


if __name__ == "__main__":
    main()
