#!/usr/bin/env bash
# graspsim quality FILE: one JSON line per grasp; bad input names the line, exit 2, no stdout
set -u
exe=$1
out=$2
mkdir -p "$out"
# six frictionless contacts at the face centres of a unit cube: force closure
cat > "$out/good.jsonl" <<'JSON'
{"contacts": [{"p": [1,0,0], "n": [-1,0,0]}, {"p": [-1,0,0], "n": [1,0,0]}, {"p": [0,1,0], "n": [0,-1,0]}, {"p": [0,-1,0], "n": [0,1,0]}, {"p": [0,0,1], "n": [0,0,-1]}, {"p": [0,0,-1], "n": [0,0,1]}], "mu": 0.5}
{"contacts": [{"p": [1,0,0], "n": [-1,0,0]}, {"p": [-1,0,0], "n": [1,0,0]}], "mu": 0.5}
JSON
"$exe" quality "$out/good.jsonl" > "$out/good.out" 2> "$out/good.err" || { echo "good input failed"; cat "$out/good.err"; exit 1; }
[ "$(wc -l < "$out/good.out")" -eq 2 ] || { echo "expected 2 result lines"; cat "$out/good.out"; exit 1; }
head -1 "$out/good.out" | grep -q '"force_closure":true' || { echo "cube grasp not force closure"; cat "$out/good.out"; exit 1; }
sed -n 2p "$out/good.out" | grep -q '"force_closure":false' || { echo "two antipodal contacts reported force closure"; exit 1; }
grep -q '"time_ms"' "$out/good.out" || { echo "no time_ms"; exit 1; }
# a zero normal on line 2
printf '%s\n' '{"contacts": [{"p": [1,0,0], "n": [-1,0,0]}]}' '{"contacts": [{"p": [1,0,0], "n": [0,0,0]}]}' > "$out/bad.jsonl"
"$exe" quality "$out/bad.jsonl" > "$out/bad.out" 2> "$out/bad.err"
rc=$?
[ $rc -eq 2 ] || { echo "bad input exit $rc, expected 2"; exit 1; }
grep -q "line 2" "$out/bad.err" || { echo "message does not name line 2"; cat "$out/bad.err"; exit 1; }
[ ! -s "$out/bad.out" ] || { echo "stdout not empty on bad input"; exit 1; }
# a missing file
"$exe" quality "$out/missing.jsonl" > /dev/null 2> "$out/missing.err"
[ $? -eq 2 ] && grep -q "missing.jsonl" "$out/missing.err" || { echo "missing file not reported"; exit 1; }
echo "quality cli: ok"
