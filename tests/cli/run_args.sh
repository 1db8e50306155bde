#!/usr/bin/env bash
# a script sees its arguments in `arg` and `...`; os.exit(n) exits with n and flushes stdout;
# a script can be read from standard input with `run -`.
set -u
exe=$1 out=$2
mkdir -p "$out"
fail() { echo "FAIL: $*" >&2; exit 1; }

cat >"$out/args.lua" <<'LUA'
local a, b = ...
print(arg[0], arg[1], arg[2], #arg, select("#", ...), a, b, arg[-1])
LUA
line=$("$exe" run "$out/args.lua" one "two words")
rc=$?
[ "$rc" -eq 0 ] || fail "args: exit $rc"
expected="$out/args.lua	one	two words	2	2	one	two words	run"
[ "$line" = "$expected" ] || fail "args: got '$line', expected '$expected'"

# stdout redirected to a file is fully buffered: os.exit must still flush it
printf 'io.write("partial line, no newline")\nprint(" and more")\nos.exit(3)\n' >"$out/exit.lua"
"$exe" run "$out/exit.lua" >"$out/exit.out" 2>"$out/exit.err"
rc=$?
[ "$rc" -eq 3 ] || fail "os.exit(3): exit $rc"
[ "$(cat "$out/exit.out")" = "partial line, no newline and more" ] || fail "os.exit lost output: '$(cat "$out/exit.out")'"
printf 'os.exit(false)\n' >"$out/exit_false.lua"
"$exe" run "$out/exit_false.lua"
rc=$?
[ "$rc" -eq 1 ] || fail "os.exit(false): exit $rc"

got=$(echo 'print(graspsim.json_encode({arg[0], ...}))' | "$exe" run - x y)
[ "$got" = '["-","x","y"]' ] || fail "run -: got '$got'"
echo "ok"
