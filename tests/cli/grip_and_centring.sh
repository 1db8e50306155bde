#!/usr/bin/env bash
# the hold test's grip grows until the object holds (pipeline.grips, pipeline.hold): a 0.42 kg
# box pinched by the thumb against three fingers slips at the person's starting precision grip
# and holds at a stronger one, each a doubling; a given grip is the only one tried. And a
# precision grasp closed off the middle of a pen is centred (pipeline.centre): its forces
# balance (force closure) only after the hand moves by the radius times the mean normal.
set -u
exe=$1 out=$2
rm -rf "$out"
mkdir -p "$out"
cat >"$out/grip.lua" <<LUA
local pipeline = require "graspsim.pipeline"
local la = require "graspsim.linalg"
local ctx = pipeline.setup{}
-- the ladder: 1.5% of a man's 538 N (Mathiowetz 1985) doubled up to 30%, the cap last
local g = pipeline.grips(ctx, "precision")
assert(#g == 6 and math.abs(g[1] - 0.015 * 538) < 1e-9 and math.abs(g[#g] - 0.3 * 538) < 1e-9, "ladder " .. #g)
for i = 2, #g - 1 do assert(math.abs(g[i] - 2 * g[i - 1]) < 1e-9, "not a doubling at " .. i) end
assert(#pipeline.grips(ctx, "precision", { grip = 20 }) == 1, "a given grip is the only one")
assert(pipeline.grips(ctx, "power")[1] > g[1], "power grips start stronger")

-- the juice box of bench/validity_objects.lua (70 x 40 x 150 mm, 1000 kg/m3: 0.42 kg)
local V = dofile(graspsim.path_join(graspsim.data_dir, "bench", "validity_objects.lua"))
local path = "$out/juice_box.obj"
for _, e in ipairs(V.list()) do if e.name == "juice_box" then assert(V.write(e, path)) end end
local box = assert(pipeline.object(ctx, path))
local plan = pipeline.plan(ctx, box, { k = 4, hold = "gravity" })
local grown
for _, c in ipairs(plan.candidates) do
  local t = c.hold and c.hold.grips_tried
  if t and #t > 1 and c.hold.holds_gravity_all then grown = c end
end
assert(grown, "no pinch needed a stronger grip: " .. tostring(plan.message))
local t = grown.hold.grips_tried
assert(t[1].gravity_held < 6 and t[#t].gravity_held == 6, "the first grip held, or the last did not")
assert(grown.hold.grip_effort == t[#t].grip, "the reported grip is not the one that held")
assert(math.abs(grown.hold.grip_fraction - grown.hold.grip_effort / 538) < 1e-9, "grip fraction")
print(("the pinch slipped at %.1f N and held at %.1f N"):format(t[1].grip, t[#t].grip))

-- centring: a tripod closed on a 10 mm pen
local pen = assert(pipeline.object(ctx, graspsim.mesh.cylinder{ radius = 0.005, height = 0.14, segments = 32 }))
local aligned = pipeline.align(ctx, pen, "tripod")
local clusters = pipeline.cluster(ctx, aligned, { k = 9 })
local centred = 0
for _, grp in ipairs(clusters.groups) do
  local c = pipeline.candidate(ctx, pen, "tripod", aligned.alignments[grp.medoid], grp.size)
  pipeline.seat(ctx, pen, c)
  local q_open = c.q
  pipeline.close(ctx, pen, c)
  pipeline.clear_overlap(ctx, pen, c)
  local before = pipeline.quality(ctx, pen, c).epsilon
  local X_before = c.X_OH
  if pipeline.centre(ctx, pen, c, q_open) > 0 then
    local after = pipeline.quality(ctx, pen, c).epsilon
    assert(after >= before, ("centring lowered epsilon %.4f -> %.4f"):format(before, after))
    local moved = la.distance(la.position(X_before), la.position(c.X_OH))
    assert(moved > 0 and moved <= 3 * pipeline.centre_defaults.max_move, "moved " .. moved)
    if before == 0 and after > 0 then centred = centred + 1 end
  end
end
assert(centred >= 1, "no tripod on the pen became force closure by centring")
print(("%d tripods on the pen became force closure by centring"):format(centred))
LUA
"$exe" run "$out/grip.lua" || { echo "FAIL: grip or centring" >&2; exit 1; }
