#!/usr/bin/env bash
# graspsim hold without a pose: the planner's best grasp (a wrap round a 32 mm handle, not a
# claw beside it), held with the full test: the breakaway table with a prediction per run,
# hold.json (with report.json's hold record: breakaway per run, grip_force_N, friction),
# hold.png (two views, the force arrows' scale written on it) and breakaway.png written; a bad
# option exits 2 with nothing run
set -u
exe=$1 out=$2
rm -rf "$out"
mkdir -p "$out"
fail() { echo "FAIL: $*" >&2; exit 1; }
cat >"$out/make.lua" <<LUA
local V = dofile(graspsim.path_join(graspsim.data_dir, "bench", "validity_objects.lua"))
for _, o in ipairs(V.list()) do
  if o.name == "handle_32mm" then assert(V.write(o, "$out/handle.obj")) end
end
LUA
"$exe" run "$out/make.lua" || fail "could not write the handle"
"$exe" hold "$out/handle.obj" --out "$out/h" >"$out/stdout" 2>"$out/stderr"
rc=$?
[ "$rc" -eq 0 ] || fail "hold: exit $rc: $(cat "$out/stderr")"
grep -q "^grasp: the planner's best" "$out/stdout" || fail "no planned grasp: $(head -3 "$out/stdout")"
grep -qE "^closed: ([6-9]|1[0-9]) links touch" "$out/stdout" || fail "not a wrap: $(grep '^closed' "$out/stdout")"
grep -qE "^gravity -z +yes" "$out/stdout" || fail "gravity -z not held: $(grep '^gravity' "$out/stdout")"
grep -qE "^safety factor .*measured [0-9]" "$out/stdout" || fail "no measured safety factor: $(grep '^safety' "$out/stdout")"
[ "$(grep -cE '^(force|torque) ' "$out/stdout")" -eq 20 ] || fail "expected 20 force and torque ramps"
[ -s "$out/h/hold.json" ] && [ -s "$out/h/hold.png" ] && [ -s "$out/h/breakaway.png" ] ||
  fail "hold.json, hold.png or breakaway.png missing"
cat >"$out/check.lua" <<LUA
local f = assert(io.open("$out/h/hold.json"))
local j = assert(graspsim.json_decode(f:read("a")))
local n = 0
for _, r in ipairs(j.result.hold.results) do
  if r.kind == "force" and type(r.predicted) == "number" then n = n + 1 end
end
assert(n >= 10, ("only %d force ramps have a prediction"):format(n))
-- the hold record: every run with its kind, direction and measured and predicted breakaway
local h = j.hold
assert(type(h.grip_force_N) == "number" and h.grip_force_N > 0, "no grip_force_N")
assert(type(h.friction) == "number" and h.friction > 0, "no friction")
assert(#h.breakaway == #j.result.hold.results, "breakaway: one entry per run")
local ramps = 0
for _, b in ipairs(h.breakaway) do
  assert(b.kind and b.direction and b.capped ~= nil, "breakaway entry without kind, direction or capped")
  if b.kind ~= "gravity" then
    assert(type(b.measured) == "number", b.name .. ": no measured breakaway")
    ramps = ramps + 1
  end
end
assert(ramps == 21, ("expected 21 ramps, got %d"):format(ramps))
assert(type(h.safety_factor) == "number" and h.safety_factor > 1, "the wrap's measured safety factor: " .. tostring(h.safety_factor))
LUA
"$exe" run "$out/check.lua" || fail "hold.json lacks the predictions"
"$exe" hold "$out/handle.obj" --pose 1,2,3 --out "$out/bad" >"$out/stdout" 2>"$out/stderr"
[ $? -eq 2 ] || fail "--pose with 3 numbers: expected exit 2"
echo ok
