"""Shared pieces of the FNPT validation scripts (scripts/validate_fnpt_*.py): the dispersion
relation, probes.csv reading, running a case with --set overrides (or reusing a finished run),
harmonic analysis of a gauge, and Mansard & Funke's (1980) incident/reflected split.
"""
import csv
import io
import json
import math
import os
import subprocess

import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from refdata import run_hyflume  # noqa: E402

G = 9.81


def wavenumber(omega, d, g=G):
    """k of omega^2 = g k tanh(k d), by Newton iteration."""
    k = omega * omega / g
    for _ in range(100):
        k -= (g * k * math.tanh(k * d) - omega * omega) / (g * math.tanh(k * d) + g * k * d / math.cosh(k * d) ** 2)
    return k


def parse_csv(text):
    """A CSV table with a header line as {column name: numpy array}."""
    rows = list(csv.reader(io.StringIO(text)))
    data = np.array([[float(v) for v in r] for r in rows[1:]])
    return {h: data[:, i] for i, h in enumerate(rows[0])}


def read_csv(path):
    """probes.csv, steps.csv: {column name: numpy array}."""
    with open(path) as f:
        return parse_csv(f.read())


def run_case(hyflume, case, out, sets, reuse=False, check=True):
    """Run `case` into `out` with --set overrides (unless reuse and a finished run is there);
    returns (run.json, probes). check=False: a run that stops early (exit code 3) is analysed too,
    its exit code in run.json["exit_code"] (for a reused run: 0 if its status is ok, else 3, the
    code of every numerical stop)."""
    cmd = [hyflume, "run", case, "--out", out] + sum([["--set", s] for s in sets], [])
    code = None
    if not (reuse and os.path.exists(os.path.join(out, "run.json"))):
        if reuse:
            print(f"note: no finished run in {out} to reuse: running it", flush=True)
        print("$", " ".join(cmd), flush=True)
        code = run_hyflume(cmd, check=check, stdout=subprocess.DEVNULL).returncode
    with open(os.path.join(out, "run.json")) as f:
        js = json.load(f)
    if not check:
        js["exit_code"] = code if code is not None else (0 if js.get("status") == "ok" else 3)
    return js, read_csv(os.path.join(out, "probes.csv"))


def sloshing_reference(hyflume, length, depth, amplitude, omega, x, t_end, dt=0.005, modes=400):
    """Linear sloshing solution (waves::LinearSloshingTank) at x from `hyflume reference sloshing`."""
    cmd = [hyflume, "reference", "sloshing", "--length", str(length), "--depth", str(depth), "--amplitude",
           str(amplitude), "--omega", str(omega), "--modes", str(modes), "--x", str(x), "--t-end", str(t_end),
           "--dt", str(dt)]
    return parse_csv(run_hyflume(cmd, check=True, capture_output=True, text=True).stdout)


def harmonics(t, y, omega, t0, t1, n_max=3):
    """Complex amplitudes B_n, n = 1..n_max, with y ~ B_0 + sum Re(B_n e^{i n omega t}), by least
    squares over the whole periods in [t0, t1]."""
    period = 2 * math.pi / omega
    periods = int((t1 - t0) / period + 1e-9)
    m = (t >= t0) & (t <= t0 + periods * period + 1e-9)
    tt, yy = t[m], y[m]
    cols = [np.ones_like(tt)]
    for j in range(1, n_max + 1):
        cols += [np.cos(j * omega * tt), np.sin(j * omega * tt)]
    c = np.linalg.lstsq(np.vstack(cols).T, yy, rcond=None)[0]
    return [c[2 * n - 1] - 1j * c[2 * n] for n in range(1, n_max + 1)]


def mansard_funke(B, xs, k):
    """Incident and reflected amplitudes (|Z_I|, |Z_R|) from the complex first harmonics B at
    gauges xs (Mansard & Funke 1980): least squares of B_p = Z_I e^{-i k x_p} + Z_R e^{i k x_p}."""
    xs = np.asarray(xs, dtype=float)
    M = np.vstack([np.exp(-1j * k * xs), np.exp(1j * k * xs)]).T
    zi, zr = np.linalg.lstsq(M, np.asarray(B), rcond=None)[0]
    return abs(zi), abs(zr)


def stokes_a2(a1, k, d):
    """Stokes second-order bound amplitude for first-harmonic amplitude a1 (Dean & Dalrymple 1984 §11)."""
    kh = k * d
    return k * a1 ** 2 * math.cosh(kh) * (2 + math.cosh(2 * kh)) / (4 * math.sinh(kh) ** 3)
