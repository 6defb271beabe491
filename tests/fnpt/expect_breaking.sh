#!/bin/bash
# ctest fnpt.breaking_stops_on_the_slope: cases/fnpt_breaking.prm (solitary wave H/d = 0.285 on a
# 1:15 slope, Li & Raichlen 2003) at coarse resolution must stop with exit code 3 and report in
# run.json where and when breaking starts: on the slope (toe at x = 4 m, shelf at 6.7 m), after
# the crest has passed the toe (the wave starts at x = 2 m and travels at about 1.6 m/s).
# usage: expect_breaking.sh HYFLUME CASE [--set ...]
set -u
hyflume=$1; case_file=$2; shift 2
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$hyflume" run "$case_file" --out "$out/run" --set "Time/Snapshot interval=0" "$@" > "$out/stdout" 2>&1
rc=$?
if [ $rc -ne 3 ]; then
  echo "expected exit code 3 (breaking), got $rc"; tail -5 "$out/stdout"; exit 1
fi
grep -q "breaking" "$out/run/log.txt" || { echo "log.txt does not mention breaking"; exit 1; }
/usr/bin/python3 - "$out/run/run.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
b = j.get("breaking")
if not b:
    sys.exit("run.json has no breaking report: " + json.dumps(j.get("message")))
print("breaking at t = %.3f s, x = %.3f m (%s = %.3f); message: %s" % (b["time"], b["x"], b["criterion"], b["value"], j["message"]))
if not (4.0 < b["x"] < 6.7):
    sys.exit("breaking reported at x = %g m, not on the slope (4 m < x < 6.7 m)" % b["x"])
if not (b["time"] > 1.0):
    sys.exit("breaking reported at t = %g s, before the crest reaches the slope" % b["time"])
if j["status"] != "failed" or "t = " not in j["message"]:
    sys.exit("status/message do not say when: %s / %s" % (j["status"], j["message"]))
PY
