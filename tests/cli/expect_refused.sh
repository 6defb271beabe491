#!/bin/bash
# usage: expect_refused.sh HYFLUME EXPECTED_TEXT ARGS...
# Runs `HYFLUME ARGS...` and passes if it exits with code 2 (input refused) and its error output
# contains EXPECTED_TEXT (the entry the message must name), without creating an output folder.
hyflume="$1"; expected="$2"; shift 2
out=$(mktemp -d)
cd "$out" || exit 1
msg=$("$hyflume" "$@" 2>&1)
rc=$?
status=0
if [ "$rc" -ne 2 ]; then
  echo "FAIL: exit code $rc, expected 2"; status=1
fi
if ! grep -qF -- "$expected" <<<"$msg"; then
  echo "FAIL: message does not name '$expected'"; status=1
fi
# The program's own message, not a library's dump beside it (muparser's "Errc: <11>"), and for
# `check` not the parameter listing of a case it refuses.
if grep -qE '^(Message|Formula|Token|Position|Errc): |^Case/Name = ' <<<"$msg"; then
  echo "FAIL: a library's diagnostic or the parameter listing beside the refusal"; status=1
fi
if [ -d "$out/runs" ]; then
  echo "FAIL: an output folder was created for refused input"; status=1
fi
echo "--- output:"; echo "$msg"
rm -rf "$out"
exit $status
