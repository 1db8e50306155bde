#!/usr/bin/env bash
# --units on every command that reads a mesh (plan, match, hold): the same object given in cm
# and as --scale 0.01 gives the same answer; an unknown unit is refused naming it (exit 2)
set -u
exe=$1 out=$2
data=$(cd "$(dirname "$0")/../data/meshes" && pwd)
rm -rf "$out"
mkdir -p "$out"
fail() { echo "FAIL: $*" >&2; exit 1; }
for cmd in plan match hold; do
  "$exe" "$cmd" "$data/cube.obj" --units furlong --out "$out/$cmd-bad" >"$out/stdout" 2>"$out/stderr"
  rc=$?
  [ "$rc" -eq 2 ] || fail "$cmd --units furlong: exit $rc, expected 2"
  grep -qF -- "--units: 'furlong' is not one of m, cm, mm, in" "$out/stderr" || fail "$cmd: $(cat "$out/stderr")"
done
# (exit 0 or 1: a ranking either way, an alignment or none)
"$exe" match "$data/cube.obj" --units cm --out "$out/cm" >"$out/cm.txt" 2>&1
[ $? -le 1 ] || fail "match --units cm: $(cat "$out/cm.txt")"
"$exe" match "$data/cube.obj" --scale 0.01 --out "$out/scale" >"$out/scale.txt" 2>&1
[ $? -le 1 ] || fail "match --scale 0.01: $(cat "$out/scale.txt")"
diff <(grep -E '^[0-9]' "$out/cm.txt") <(grep -E '^[0-9]' "$out/scale.txt") >/dev/null || fail "--units cm and --scale 0.01 differ"
grep -qE '^[0-9]' "$out/cm.txt" || fail "no ranking printed: $(cat "$out/cm.txt")"
echo ok
