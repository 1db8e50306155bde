#!/usr/bin/env bash
# a script error exits 1 with file:line and a traceback on stderr: runtime errors, syntax
# errors, errors inside a required module, errors raised by C++ bindings.
set -u
exe=$1 out=$2
mkdir -p "$out"
fail() { echo "FAIL: $*" >&2; exit 1; }

expect_error() {  # script-name expected-text
  "$exe" run "$out/$1" >"$out/stdout" 2>"$out/stderr"
  local rc=$?
  [ "$rc" -eq 1 ] || fail "$1: exit $rc, expected 1"
  grep -qF -- "$2" "$out/stderr" || fail "$1: '$2' not on stderr: $(cat "$out/stderr")"
}

printf 'print("before")\nlocal function f()\n  error("boom")\nend\nf()\n' >"$out/boom.lua"
expect_error boom.lua "boom.lua:3: boom"
grep -q "stack traceback:" "$out/stderr" || fail "no traceback: $(cat "$out/stderr")"
grep -q "boom.lua:5:" "$out/stderr" || fail "traceback lacks the caller line"
grep -q "before" "$out/stdout" || fail "stdout before the error was lost"

printf 'local a = 1\nlocal b = = 2\n' >"$out/syntax.lua"
expect_error syntax.lua "syntax.lua:2:"

# an error raised by a C++ binding carries the script position
printf '\n\ngraspsim.mkdir_p({})\n' >"$out/binding.lua"
expect_error binding.lua "binding.lua:3: bad argument #1 to 'mkdir_p' (string expected, got table)"

# an error in a module found through package.path (GRASPSIM_DATA_DIR points at a scratch tree)
mkdir -p "$out/data/lua/graspsim"
printf 'local M = {}\nlocal x = nil\nreturn x.field\n' >"$out/data/lua/graspsim/broken.lua"
printf 'require "graspsim.broken"\n' >"$out/req.lua"
GRASPSIM_DATA_DIR="$out/data" "$exe" run "$out/req.lua" >"$out/stdout" 2>"$out/stderr"
rc=$?
[ "$rc" -eq 1 ] || fail "module error: exit $rc, expected 1"
grep -q "broken.lua:3:" "$out/stderr" || fail "module error lacks file:line: $(cat "$out/stderr")"

# usage errors from scripts exit 2 without a traceback
printf 'graspsim.usage_error("need --out")\n' >"$out/usage.lua"
"$exe" run "$out/usage.lua" >"$out/stdout" 2>"$out/stderr"
rc=$?
[ "$rc" -eq 2 ] || fail "usage_error: exit $rc, expected 2"
[ "$(cat "$out/stderr")" = "graspsim: need --out" ] || fail "usage_error text: $(cat "$out/stderr")"
echo "ok"
