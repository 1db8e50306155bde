#!/usr/bin/env bash
# an unknown command exits 2, names the command and lists the commands.
set -u
exe=$1 out=$2
mkdir -p "$out"
fail() { echo "FAIL: $*" >&2; exit 1; }

"$exe" frobnicate --x >"$out/stdout" 2>"$out/stderr"
rc=$?
[ "$rc" -eq 2 ] || fail "exit $rc, expected 2"
grep -q "unknown command 'frobnicate'" "$out/stderr" || fail "command not named: $(cat "$out/stderr")"
grep -q "^  help " "$out/stderr" || fail "no command list: $(cat "$out/stderr")"
grep -q "^  run " "$out/stderr" || fail "run not listed: $(cat "$out/stderr")"

# a script name given as a command gets a hint
"$exe" myscript.lua >"$out/stdout" 2>"$out/stderr"
rc=$?
[ "$rc" -eq 2 ] || fail "myscript.lua: exit $rc, expected 2"
grep -q "graspsim run myscript.lua" "$out/stderr" || fail "no run hint: $(cat "$out/stderr")"

# no path tricks: a command name is a plain word
"$exe" ../lua/commands/help >"$out/stdout" 2>"$out/stderr"
rc=$?
[ "$rc" -eq 2 ] || fail "path as command: exit $rc, expected 2"
echo "ok"
