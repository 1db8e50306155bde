#!/usr/bin/env bash
# graspsim batch: one JSON line per object as it finishes, failures recorded and the batch
# goes on, a rerun skips finished objects, --retry-failed reruns failures, shards split the
# list without overlap, and bad lists are refused.
set -u
exe=$1 out=$2
data=$(cd "$(dirname "$0")/../data/meshes" && pwd)
rm -rf "$out"
mkdir -p "$out"
fail() { echo "FAIL: $*" >&2; exit 1; }

# relative paths are relative to the list; a comment; a scale; a missing and a malformed mesh
cp "$data/cube.obj" "$data/bad_nan.obj" "$out/"
cat >"$out/list.txt" <<LIST
# objects for the batch test
cube.obj 0.05
missing.obj
bad_nan.obj
cube.obj 0.001   # too small to grasp
LIST
run() { "$exe" batch "$out/list.txt" --out "$out/b" --hold none --no-images --count 300 "$@" >"$out/stdout" 2>"$out/stderr"; }
run --jobs 2
rc=$?
[ "$rc" -eq 1 ] || fail "exit $rc with failed objects, expected 1; stderr: $(cat "$out/stderr")"
res="$out/b/results.jsonl"
[ "$(wc -l <"$res")" -eq 4 ] || fail "expected 4 result lines: $(cat "$res")"
grep -q '"index":2,.*"status":"failed"' "$res" || fail "missing mesh not recorded as failed: $(cat "$res")"
grep -q "missing.obj': file not found" "$res" || fail "the failure message does not name the file: $(cat "$res")"
grep -q '"index":3,.*"status":"failed"' "$res" || fail "malformed mesh not recorded as failed"
grep -q '"index":4,.*"status":"no_grasp"' "$res" || fail "tiny cube not recorded as no_grasp: $(cat "$res")"
grep -q '"index":1,' "$res" || fail "cube missing from the results"
# the cube (10 mm box, read as metres: 1 m) either has a valid grasp or says why not: a
# status of ok only with a valid best candidate
cube=$(grep '"index":1,' "$res")
if echo "$cube" | grep -q '"status":"ok"'; then
  echo "$cube" | grep -q '"valid":true' || fail "ok without a valid best candidate: $cube"
else
  echo "$cube" | grep -qE '"status":"(invalid|no_grasp)"' || fail "the cube's status: $cube"
fi
grep -qE "batch: [0-9]+ valid, [0-9]+ invalid, [0-9]+ out of reach, [0-9]+ without a grasp, [0-9]+ failed" "$out/stdout" || fail "no counts: $(cat "$out/stdout")"
[ -s "$out/b/objects/001_cube/report.json" ] || fail "no per-object report"

# a rerun does nothing; --retry-failed reruns exactly the two failures
run --jobs 2
[ "$(wc -l <"$res")" -eq 4 ] || fail "a rerun ran finished objects again"
grep -q "0 to run, 4 already done" "$out/stderr" || fail "rerun: $(cat "$out/stderr")"
run --retry-failed
[ "$(wc -l <"$res")" -eq 6 ] || fail "--retry-failed should add 2 lines: $(cat "$res")"

# an interrupted write (a cut last line) is ignored and that object redone
head -c -20 "$res" >"$out/cut.jsonl" && head -n 3 "$res" >"$out/b/results.jsonl" && tail -n 1 "$out/cut.jsonl" | head -c 40 >>"$out/b/results.jsonl"
run
tail -n 1 "$res" | grep -q '^{' || fail "after a cut line the results file is not valid JSON Lines"

# shards: 0/2 takes lines 1 and 3, 1/2 lines 2 and 4, each in its own results file
run --shard 0/2
[ -s "$out/b/results-0-of-2.jsonl" ] || fail "no shard results file"
[ "$(grep -c '"index":[13],' "$out/b/results-0-of-2.jsonl")" -eq 2 ] || fail "shard 0/2 took the wrong objects"
run --shard 1/2
[ "$(grep -c '"index":[24],' "$out/b/results-1-of-2.jsonl")" -eq 2 ] || fail "shard 1/2 took the wrong objects"

# the largest mesh file runs first (one process: results in start order), whatever the list order
printf 'bad_nan.obj\ncube.obj 0.05\n' >"$out/order.txt"
cp "$data/bad_nan.obj" "$data/cube.obj" "$out/" 2>/dev/null
"$exe" batch "$out/order.txt" --out "$out/o" --jobs 1 --hold none --no-images --count 300 >"$out/stdout" 2>"$out/stderr"
[ "$(head -n 1 "$out/o/results.jsonl" | grep -c '"index":2,')" -eq 1 ] || fail "the larger cube.obj did not run first: $(cat "$out/o/results.jsonl")"

# bad lists and options
"$exe" batch "$out/nolist.txt" >"$out/stdout" 2>"$out/stderr"; rc=$?
[ "$rc" -eq 2 ] && grep -qF "nolist.txt" "$out/stderr" || fail "missing list: exit $rc, $(cat "$out/stderr")"
printf 'cube.obj zero\n' >"$out/badscale.txt"
"$exe" batch "$out/badscale.txt" >"$out/stdout" 2>"$out/stderr"; rc=$?
[ "$rc" -eq 2 ] && grep -qF "badscale.txt:1: the scale 'zero'" "$out/stderr" || fail "bad scale: exit $rc, $(cat "$out/stderr")"
"$exe" batch "$out/list.txt" --shard 2/2 >"$out/stdout" 2>"$out/stderr"; rc=$?
[ "$rc" -eq 2 ] && grep -qF -- "--shard must be I/N" "$out/stderr" || fail "bad shard: exit $rc, $(cat "$out/stderr")"
echo "ok"
