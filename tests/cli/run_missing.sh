#!/usr/bin/env bash
# `graspsim run` on a missing script exits 2 and names the file; `run` without a script exits 2.
set -u
exe=$1 out=$2
mkdir -p "$out"
fail() { echo "FAIL: $*" >&2; exit 1; }

"$exe" run "$out/no_such_script.lua" >"$out/stdout" 2>"$out/stderr"
rc=$?
[ "$rc" -eq 2 ] || fail "missing script: exit $rc, expected 2"
grep -q "no_such_script.lua" "$out/stderr" || fail "missing script not named: $(cat "$out/stderr")"

"$exe" run >"$out/stdout" 2>"$out/stderr"
rc=$?
[ "$rc" -eq 2 ] || fail "run without script: exit $rc, expected 2"
grep -q "usage: graspsim run \[--timeout SECONDS\] \[--sandbox" "$out/stderr" || fail "no usage line: $(cat "$out/stderr")"
echo "ok"
