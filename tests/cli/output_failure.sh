#!/bin/bash
# usage: output_failure.sh HYFLUME CASE   (an SPH or an FNPT case)
# A run whose probes.csv cannot be written (here a link to /dev/full, which answers every write
# with "No space left on device", as a full disk does) must stop with exit code 4, say which file
# in its error output, and leave a readable run.json with status "failed" and that message.
hyflume="$1"; case="$2"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
mkdir -p "$out/run"
ln -s /dev/full "$out/run/probes.csv"
msg=$("$hyflume" run "$case" --out "$out/run" --threads 1 --set "Time/End time=0.05" \
      --set "Time/Snapshot interval=0" 2>&1)
rc=$?
echo "--- output:"; echo "$msg"
status=0
[ "$rc" -eq 4 ] || { echo "FAIL: exit code $rc, expected 4"; status=1; }
grep -qF "probes.csv" <<<"$msg" || { echo "FAIL: the error output does not name probes.csv"; status=1; }
/usr/bin/python3 - "$out/run/run.json" <<'PY' || status=1
import json, sys
r = json.load(open(sys.argv[1]))
ok = r["status"] == "failed" and "probes.csv" in r["message"] and "output failure" in r["message"]
print("run.json:", r["status"], "|", r["message"])
sys.exit(0 if ok else 1)
PY
exit $status
