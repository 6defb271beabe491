#!/bin/bash
# usage: fnpt_time_series_paddle.sh HYFLUME CASE
# The FNPT paddle driven by a stroke record (Wavemaker/Signal = time_series, a CSV of t, X)
# generates the waves of the same motion given analytically (Signal = sinusoidal with its ramp):
# the elevations at three gauges agree to 1e-3 of the wave height (measured: 2e-4; the record
# samples the motion every 0.01 s, 200 times a period), and the time step derived from the
# record's own time scale max|X'| / max|X| is within 1 % of the one Steps per period gives the
# sinusoid (omega).
set -u
hyflume="$1"; flume="$2"
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
/usr/bin/python3 -c "
import numpy as np
t = np.arange(0, 8.0001, 0.01)
ramp = np.where(t < 4, 0.5 * (1 - np.cos(np.pi * t / 4)), 1.0)
np.savetxt('$work/stroke.csv', np.c_[t, 0.1 * ramp * np.sin(3.13 * t)], delimiter=',', header='t,X', comments='', fmt='%.12g')
" || fail "cannot write the stroke record"
common=(--threads 1 --set "Time/End time=8" --set "FNPT/Mesh/Cells along x=60" --set "Time/Snapshot interval=0")
sinusoid=(--set "Wavemaker/Signal=sinusoidal" --set "Wavemaker/Stroke=0.2" --set "Wavemaker/Angular frequency=3.13"
          --set "Wavemaker/Ramp time=4")
# The record run is told another stroke, frequency and ramp: were it to fall back to them, its
# waves and its time step would be another paddle's.
record=(--set "Wavemaker/Signal=time_series" --set "Wavemaker/Time series file=$work/stroke.csv"
        --set "Wavemaker/Stroke=0.05" --set "Wavemaker/Angular frequency=2" --set "Wavemaker/Ramp time=1")
# With the derived time steps (check), then with one step for both (the runs).
for k in sin ts; do
  if [ $k = sin ]; then signal=("${sinusoid[@]}"); else signal=("${record[@]}"); fi
  "$hyflume" check "$flume" "${common[@]:2}" "${signal[@]}" > "$work/$k.check" 2>&1 || fail "check ($k) exited $?: $(tail -2 "$work/$k.check")"
  "$hyflume" run "$flume" "${common[@]}" "${signal[@]}" --set "FNPT/Time stepping/Time step=0.04" --out "$work/$k" \
    > "$work/$k.log" 2>&1 || fail "run ($k) exited $?: $(tail -2 "$work/$k.log")"
done
/usr/bin/python3 - "$work" <<'PY' || fail "the time-series paddle does not make the sinusoid's waves"
import re, sys
import numpy as np
w = sys.argv[1]
dt = [float(re.search(r"time step ([0-9.e+-]+) s", open(f"{w}/{k}.check").read()).group(1)) for k in ("sin", "ts")]
print(f"derived time steps: sinusoid {dt[0]:.6g} s, record {dt[1]:.6g} s")
assert abs(dt[1] - dt[0]) < 0.01 * dt[0], dt
a = np.genfromtxt(f"{w}/sin/probes.csv", delimiter=",", names=True)
b = np.genfromtxt(f"{w}/ts/probes.csv", delimiter=",", names=True)
assert len(a) == len(b) and np.array_equal(a["t"], b["t"]), "the runs' rows differ in time"
for g in ("x3h", "mf1", "x12"):
    err, height = np.abs(b[g] - a[g]).max(), a[g].max() - a[g].min()
    print(f"{g}: max |eta_record - eta_sinusoid| = {err:.3g} m, height {height:.3g} m")
    assert err < 1e-3 * height, (g, err, height)
PY
echo "ok"
