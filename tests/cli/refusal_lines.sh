#!/bin/bash
# usage: refusal_lines.sh HYFLUME CASE_DIR
# A refusal says where its value came from: the file and line that set the entry (also in a file
# the case includes, also for refusals of the runners' set-up), or the --set that gave it; a value
# set by two entries together (a tank motion's amplitude and frequency) names both and the line or
# --set of each.
set -u
hyflume="$1"; cases="$2"
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
refused() { # what the message must contain, then the arguments
  local expected="$1"; shift
  "$hyflume" "$@" > "$work/out.log" 2>&1; local rc=$?
  [ $rc -eq 2 ] || fail "$* exited $rc, expected 2: $(cat "$work/out.log")"
  grep -qF -- "$expected" "$work/out.log" || fail "the message of '$*' does not say '$expected': $(cat "$work/out.log")"
}

# A run-up gauge outside the tank, set in an included file (line 3 of it).
printf 'subsection Probes\n  # a gauge beyond the tank\n  set Run-up = r: 7\nend\n' > "$work/part.prm"
{ cat "$cases/hydrostatic.prm"; echo "include $work/part.prm"; } > "$work/main.prm"
refused "case file '$work/part.prm', line 3: entry 'Probes/Run-up'" check "$work/main.prm"
# The same value given by --set is named as such, not by a line.
refused "(the value comes from --set 'Probes/Run-up=r: 8')" check "$work/main.prm" --set "Probes/Run-up=r: 8"
grep -q ", line " "$work/out.log" && fail "a --set value was given a line of the case file: $(cat "$work/out.log")"

# A refusal of the set-up (the FNPT tank's own stability limit), with the entry set on line 35.
sed 's/^    set Steps per period = 60$/    set Steps per period = 60\n    set Time step = 0.07/' "$cases/fnpt_standing_wave.prm" > "$work/fnpt.prm"
line=$(grep -n "set Time step = 0.07" "$work/fnpt.prm" | cut -d: -f1)
[ -n "$line" ] || fail "could not set the time step in the FNPT case"
refused "case file '$work/fnpt.prm', line $line: entry 'FNPT/Time stepping/Time step' is 0.07 s, above the RK4 stability limit of this mesh" \
  check "$work/fnpt.prm"

# Two entries set the tank's speed: the amplitude from the file (its line), or the frequency from --set.
sed 's/^  set Amplitude         = 0.05/  set Amplitude         = 1e6/' "$cases/sloshing_linear.prm" > "$work/slosh.prm"
line=$(grep -n "set Amplitude         = 1e6" "$work/slosh.prm" | cut -d: -f1)
refused "entries 'Tank motion/Amplitude' and 'Tank motion/Angular frequency' move the sinusoid tank motion at" check "$work/slosh.prm"
freq_line=$(grep -n "set Angular frequency" "$work/slosh.prm" | head -1 | cut -d: -f1)
grep -qF "(set: 'Tank motion/Amplitude' on line $line, 'Tank motion/Angular frequency' on line $freq_line)" "$work/out.log" \
  || fail "the lines of the two entries are not given: $(cat "$work/out.log")"
refused "(set: 'Tank motion/Amplitude' on line $line, 'Tank motion/Angular frequency' from --set 'Tank motion/Angular frequency=3')" \
  check "$work/slosh.prm" --set "Tank motion/Angular frequency=3"
# Of two --set of one entry the last counts, and is the one named.
refused "(the value comes from --set 'Time/End time=1e-11')" check "$cases/hydrostatic.prm" --set "Time/End time=5" \
  --set "Time/End time=1e-11"
echo "ok"
