#!/usr/bin/env bash
# graspsim plan on bad input: every kind gives a message naming the input and the problem, a
# non-zero exit, and no report (nothing half-written) in the output folder.
set -u
exe=$1 out=$2
data=$(cd "$(dirname "$0")/../data/meshes" && pwd)
rm -rf "$out"
mkdir -p "$out"
fail() { echo "FAIL: $*" >&2; exit 1; }

expect() {  # expected-exit expected-text args...
  local want=$1 text=$2
  shift 2
  local dir="$out/r$RANDOM"
  "$exe" plan "$@" --out "$dir" --quiet >"$out/stdout" 2>"$out/stderr"
  local rc=$?
  [ "$rc" -eq "$want" ] || fail "plan $*: exit $rc, expected $want; stderr: $(cat "$out/stderr")"
  grep -qF -- "$text" "$out/stderr" || fail "plan $*: '$text' not on stderr: $(cat "$out/stderr")"
  [ ! -e "$dir/report.json" ] || fail "plan $*: wrote a report for bad input"
}

expect 2 "missing.obj': file not found" "$out/missing.obj"
expect 2 "bad_nan.obj" "$data/bad_nan.obj"
expect 2 "bad_parse.obj" "$data/bad_parse.obj"
expect 2 "bad_empty.obj" "$data/bad_empty.obj"
expect 2 "bad_all_degenerate.obj" "$data/bad_all_degenerate.obj"
expect 2 "bad_format.ply" "$data/bad_format.ply"
expect 2 "--units: 'furlong' is not one of m, cm, mm, in" "$data/cube.obj" --units furlong
expect 2 "--scale must be > 0, got -1" "$data/cube.obj" --scale -1
expect 2 "--k must be 0 (automatic) .. 16, got 99" --k 99
expect 2 "--hold: 'maybe' is not one of full, gravity, none" --hold maybe
expect 2 "--side: 'middle' is not right or left" --side middle
expect 2 "unknown option '--colour'" --colour red
expect 2 "expected at most one mesh file" a.obj b.obj
expect 2 "--units and --scale apply to a mesh file" --scale 2
expect 2 "--near and --radius go together" --near 0,0,0
expect 2 "--grip must be 0..1000 N, got -3" --grip -3

# a one-triangle mesh is degenerate input (exit 2), and nothing is written: not even the folder
printf 'v 0 0 0\nv 0.05 0 0\nv 0 0.05 0\nf 1 2 3\n' >"$out/one_triangle.obj"
"$exe" plan "$out/one_triangle.obj" --out "$out/one" --quiet >"$out/stdout" 2>"$out/stderr"
rc=$?
[ "$rc" -eq 2 ] || fail "one triangle: exit $rc, expected 2; stderr: $(cat "$out/stderr")"
grep -qF "one_triangle.obj: degenerate mesh (1 triangles" "$out/stderr" || fail "one triangle: $(cat "$out/stderr")"
[ ! -e "$out/one" ] || fail "one triangle: the output folder was left behind"

# an --out that is a file is refused before any work (exit 2, the message names it)
touch "$out/a_file"
"$exe" plan --out "$out/a_file" >"$out/stdout" 2>"$out/stderr"
rc=$?
[ "$rc" -eq 2 ] || fail "--out a file: exit $rc, expected 2"
grep -qF -- "--out: cannot write the report to '$out/a_file'" "$out/stderr" || fail "--out a file: $(cat "$out/stderr")"
grep -q "matching" "$out/stderr" && fail "--out a file: the plan started before the check"

# a mesh at the wrong scale (a 1 mm cube read as metres) plans nothing: exit 1, a report
# that says why, and the message names the object
"$exe" plan "$data/cube.obj" --scale 0.001 --out "$out/tiny" --quiet --hold none --no-images >"$out/stdout" 2>"$out/stderr"
rc=$?
[ "$rc" -eq 1 ] || fail "tiny cube: exit $rc, expected 1; stderr: $(cat "$out/stderr")"
grep -qF "cube.obj" "$out/stderr" || fail "tiny cube: the message does not name the object: $(cat "$out/stderr")"
[ -s "$out/tiny/report.json" ] || fail "tiny cube: no report saying why"
grep -qF '"status":"no_alignment"' <(tr -d ' \n' <"$out/tiny/report.json") || fail "tiny cube: status is not no_alignment"

# an open mesh is planned with a warning that the hold test needs a mass
"$exe" plan "$data/open_box.obj" --out "$out/open" --hold gravity --no-images >"$out/stdout" 2>"$out/stderr"
grep -qF "open_box.obj is open" "$out/stderr" || fail "open mesh: no warning: $(cat "$out/stderr")"
echo "ok"
