"""Readers for the reference data in ../shared/refdata (CSV files whose header lines start with '#'),
for hyflume's own outputs (probes.csv, run.json) and for entries of the bundled case files; and
what every script does with bad input: `fail` (a message naming what is wrong, exit code 2, no
traceback), `warn`, and `writable_folder` (an output folder checked before anything is computed)."""
import csv
import json
import os
import sys

import numpy as np


def program():
    return os.path.basename(sys.argv[0]) if sys.argv and sys.argv[0] else "hyflume script"


def fail(msg, code=2):
    """Stops the script with `msg` (what is wrong and what is allowed) and exit code 2."""
    print(f"{program()}: error: {msg}", file=sys.stderr)
    sys.exit(code)


def warn(msg):
    print(f"{program()}: warning: {msg}", file=sys.stderr)


def run_hyflume(cmd, **kwargs):
    """subprocess.run(cmd, **kwargs) of a command whose first word is the hyflume program (after
    `mpirun` and its options, if any): fail() first if the program is not there, so that a script that
    only analyses finished runs needs no build, and one that must run says so clearly."""
    import subprocess

    words = list(cmd)
    if words and os.path.basename(words[0]) == "mpirun":  # its options, then the program
        k = 1
        while k < len(words) and words[k].startswith("-"):
            k += 2 if words[k] in ("-np", "-n") else 1
        words = words[k:]
    program = words[0] if words else ""
    if not (os.path.isfile(program) and os.access(program, os.X_OK)):
        fail(f"no hyflume program at '{program}' (build it with scripts/test.sh or scripts/run-main.sh, "
             "or give its path with --hyflume or --build)")
    return subprocess.run(cmd, **kwargs)


def positive_int_list(text):
    """argparse type of a list such as '60,120,240': positive integers (a usage error otherwise,
    before anything runs)."""
    import argparse

    try:
        values = [int(v) for v in text.split(",") if v.strip()]
    except ValueError:
        values = []
    if not values or any(v <= 0 for v in values):
        raise argparse.ArgumentTypeError(f"'{text}'; allowed: positive integers separated by commas, e.g. 60,120")
    return values


def writable_folder(path):
    """Creates the output folder `path` if needed and checks that files can be written there,
    before a script computes anything (fail() otherwise)."""
    if os.path.exists(path) and not os.path.isdir(path):
        fail(f"the output folder '{path}' is a file; allowed: a folder (it is created if missing)")
    try:
        os.makedirs(path, exist_ok=True)
        probe = os.path.join(path, f".hyflume-write-test-{os.getpid()}")
        with open(probe, "w"):
            pass
        os.remove(probe)
    except OSError as e:
        fail(f"cannot write to the output folder '{path}': {e.strerror}")
    return path

HERE = os.path.dirname(os.path.abspath(__file__))
REFDATA = os.environ.get("HYFLUME_REFDATA", os.path.join(HERE, "..", "..", "shared", "refdata"))


def probe_columns(probes):
    """The probes.csv columns that a case's Probes section makes, as column -> unit: pressures in
    Pa (NAME_wet, the wetted fraction, with Write wetted fraction), gauges, fronts and run-up in
    m, forces in N/m (NAME_Fx, NAME_Fz), FNPT velocities in m/s (NAME_u, NAME_w). `probes`: the
    section's entries, name -> value (run.json "parameters" -> "Probes")."""
    def names(entry, sep=";"):
        text = str(probes.get(entry, "")).strip()
        if text in ('""', "''"):  # `hyflume check` prints an empty value so
            text = ""
        items = [i for i in text.split(sep) if i.strip()]
        return [i.split(":")[0].strip() for i in items] if sep == ";" else [i.strip() for i in items]

    units = {}
    wetted = str(probes.get("Write wetted fraction", "false")).lower() == "true"
    for n in names("Pressure") + names("Paddle pressure"):
        units[n] = "Pa"
        if wetted:
            units[n + "_wet"] = "-"
    for n in names("Gauges") + names("Run-up") + names("Fronts", ","):
        units[n] = "m"
    for n in names("Forces") + names("Paddle force", ","):
        units[n + "_Fx"] = units[n + "_Fz"] = "N/m"
    for n in names("Velocity"):
        units[n + "_u"] = units[n + "_w"] = "m/s"
    return units


def read_csv(path):
    """Returns a dict column name -> numpy array (NaN where a cell is empty), skipping '#' lines.
    A last row with fewer cells than the header (a run still writing, or killed mid-row) is
    dropped with a warning. A file that cannot be read raises OSError, an empty one ValueError
    (the caller decides: probes() refuses, plot_probes.py goes on without a reference)."""
    with open(path) as f:
        rows = [r for r in csv.reader(line for line in f if not line.startswith("#") and line.strip())]
    if not rows:
        raise ValueError(f"'{path}' is empty")
    header, data = rows[0], rows[1:]
    if data and len(data[-1]) < len(header):
        warn(f"'{path}': its last row has {len(data[-1])} of {len(header)} cells (the run still writing, or "
             "stopped mid-row): dropped")
        data = data[:-1]
    cols = {}
    for k, name in enumerate(header):
        vals = []
        for r in data:
            try:
                vals.append(float(r[k]))
            except (ValueError, IndexError):
                vals.append(np.nan)
        cols[name.strip()] = np.array(vals)
    return cols


def refdata(name):
    return read_csv(os.path.join(REFDATA, name))


def probes(run_dir):
    """probes.csv of a run folder; fail() if `run_dir` holds none (not a run's folder)."""
    path = os.path.join(run_dir, "probes.csv")
    if not os.path.isfile(path):
        fail(f"'{run_dir}' holds no probes.csv; allowed: the output folder of a hyflume run (--out)")
    try:
        d = read_csv(path)
    except (OSError, ValueError) as e:
        fail(f"cannot read '{path}': {getattr(e, 'strerror', None) or e}; allowed: a run's probes.csv")
    if "t" not in d or len(d["t"]) == 0:
        fail(f"'{path}' has no rows of probes (a run that stopped before its first row?)")
    return d


def probe_reading(d, name, reading="fluid", wet_fraction=0.0):
    """A point pressure probe's column read after the run as `Probes/Pressure reading` and
    `Probes/Pressure wet fraction` would read it in the run, from its wetted fraction NAME_wet
    (`Probes/Write wetted fraction`): 0 (dry) where that is below wet_fraction, and times it (at
    most 1) for the membrane reading. For a point this is what the code does; a sensor face
    averages points that each read so, which its averaged column cannot redo."""
    if name + "_wet" not in d:
        raise KeyError(f"probes.csv has no column {name}_wet: rerun with Probes/Write wetted fraction = true")
    wet = d[name + "_wet"]
    p = np.where(wet >= wet_fraction, d[name], 0.0)
    return np.minimum(wet, 1.0) * p if reading == "membrane" else p


def run_info(run_dir):
    with open(os.path.join(run_dir, "run.json")) as f:
        return json.load(f)


def case_entry(case, entry):
    """The value of `set ENTRY = ...` in cases/CASE (its first occurrence, without a # comment)."""
    with open(os.path.join(HERE, "..", "cases", case)) as f:
        for line in f:
            key, _, value = line.split("#", 1)[0].strip().partition("=")
            if key.split() == ["set", *entry.split()]:
                return value.strip()
    raise KeyError(f"cases/{case}: no entry '{entry}'")
