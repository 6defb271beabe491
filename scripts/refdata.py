"""Readers for the reference data in ../shared/refdata (CSV files whose header lines start with '#'),
for hyflume's own outputs (probes.csv, run.json) and for entries of the bundled case files."""
import csv
import json
import os

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
REFDATA = os.environ.get("HYFLUME_REFDATA", os.path.join(HERE, "..", "..", "shared", "refdata"))


def read_csv(path):
    """Returns a dict column name -> numpy array (NaN where a cell is empty), skipping '#' lines."""
    with open(path) as f:
        rows = [r for r in csv.reader(line for line in f if not line.startswith("#") and line.strip())]
    header, data = rows[0], rows[1:]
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
    return read_csv(os.path.join(run_dir, "probes.csv"))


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
