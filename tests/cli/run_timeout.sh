#!/usr/bin/env bash
# graspsim run --timeout SECONDS stops a runaway script: a busy loop ends with a message naming
# the limit and exit 1 soon after the limit; a script that catches the error is ended by the
# watchdog; a script that finishes in time is unaffected; a bad value is refused (exit 2)
set -u
exe=$1 out=$2
rm -rf "$out"
mkdir -p "$out"
fail() { echo "FAIL: $*" >&2; exit 1; }
printf 'while true do end\n' >"$out/loop.lua"
printf 'while true do pcall(function() while true do end end) end\n' >"$out/stubborn.lua"
printf 'local s = 0\nfor i = 1, 1000 do s = s + i end\nprint(s)\n' >"$out/quick.lua"
start=$(date +%s)
"$exe" run --timeout 1 "$out/loop.lua" >"$out/stdout" 2>"$out/stderr"
rc=$?
[ "$rc" -eq 1 ] || fail "loop: exit $rc, expected 1"
grep -qF "ran longer than --timeout 1.0 s and was stopped" "$out/stderr" || fail "loop: $(cat "$out/stderr")"
"$exe" run --timeout 1 "$out/stubborn.lua" >"$out/stdout" 2>"$out/stderr"
rc=$?
[ "$rc" -eq 1 ] || fail "stubborn: exit $rc, expected 1"
grep -qF "did not stop; ended" "$out/stderr" || fail "stubborn: $(cat "$out/stderr")"
[ $(( $(date +%s) - start )) -le 20 ] || fail "the timeouts took too long"
"$exe" run --timeout 30 "$out/quick.lua" >"$out/stdout" 2>"$out/stderr" || fail "quick: exit $?"
grep -qx "500500" "$out/stdout" || fail "quick: $(cat "$out/stdout")"
"$exe" run --timeout -3 "$out/quick.lua" >"$out/stdout" 2>"$out/stderr"
[ $? -eq 2 ] || fail "--timeout -3 accepted"
grep -qF -- "--timeout must be a number > 0, got '-3'" "$out/stderr" || fail "bad timeout: $(cat "$out/stderr")"
echo ok
