#!/usr/bin/env bash
# graspsim.pipeline from a script: misuse raises with a message naming the option; bad objects
# give nil, message; outcomes are statuses; stages fill the candidate; the report is complete.
set -u
exe=$1 out=$2
data=$(cd "$(dirname "$0")/../data/meshes" && pwd)
rm -rf "$out"
mkdir -p "$out"
cat >"$out/api.lua" <<LUA
local pipeline = require "graspsim.pipeline"
local la = require "graspsim.linalg"
local data = "$data"
local function raises(f, text)
  local ok, err = pcall(f)
  assert(not ok, "expected an error containing: " .. text)
  assert(tostring(err):find(text, 1, true), "error '" .. tostring(err) .. "' lacks '" .. text .. "'")
end

-- misuse raises, naming the option
raises(function() pipeline.setup{ sied = "right" } end, "unknown option 'sied'")
local ctx = pipeline.setup{ seed = 3 }
raises(function() pipeline.object(ctx, data .. "/cube.obj", { units = "furlong" }) end, "unknown units 'furlong'")
raises(function() pipeline.object(ctx, data .. "/cube.obj", { scale = -2 }) end, "scale must be a positive number")

-- bad files: nil, message naming the file
local o, msg = pipeline.object(ctx, data .. "/bad_nan.obj")
assert(o == nil and msg:find("bad_nan.obj", 1, true), "bad_nan: " .. tostring(msg))
o, msg = pipeline.object(ctx, data .. "/missing.obj")
assert(o == nil and msg:find("missing.obj", 1, true), "missing: " .. tostring(msg))

-- units: a cube file in millimetres is 1000 times smaller than in metres
local cube_m = assert(pipeline.object(ctx, data .. "/cube.obj"))
local cube_mm = assert(pipeline.object(ctx, data .. "/cube.obj", { units = "mm" }))
assert(math.abs(cube_m.info.max_extent / cube_mm.info.max_extent - 1000) < 1e-6, "units")
-- the centre of mass goes where it is asked
local at = assert(pipeline.object(ctx, graspsim.mesh.sphere{ radius = 0.03 }, { position = { 0.5, -0.2, 1.1 } }))
local c = la.apply(at.X_WO, at.info.centroid)
assert(la.distance(c, { 0.5, -0.2, 1.1 }) < 1e-9, "object position")

-- an open mesh plans with a warning, and its hold test is skipped (no volume, no mass)
local open = assert(pipeline.object(ctx, data .. "/open_box.obj", { scale = 0.05 }))
assert(#open.warnings >= 1 and open.warnings[#open.warnings]:find("open"), "open mesh warning")

-- a tiny object: no alignment is a status with a message, not an error
local tiny = assert(pipeline.object(ctx, graspsim.mesh.sphere{ radius = 0.002 }))
local p = pipeline.plan(ctx, tiny, { hold = "none" })
assert(p.status == "no_alignment" and p.message:find("aligns"), "tiny: " .. tostring(p.status))

-- the stages on a handle fill the candidate
local handle = assert(pipeline.object(ctx, graspsim.mesh.cylinder{ radius = 0.02, height = 0.14 }))
local aligned = pipeline.align(ctx, handle, "small_diameter")
assert(#aligned.alignments > 0, "small_diameter on the handle")
local kept = pipeline.reach_filter(ctx, handle, aligned, 0.0)
assert(#kept.alignments + kept.rejected_reach == #aligned.alignments, "reach filter counts")
local cand = pipeline.candidate(ctx, handle, "small_diameter", kept.alignments[1], 1)
assert(la.distance(la.position(cand.X_WH), la.position(la.mul(handle.X_WO, cand.X_OH))) < 1e-12, "X_WH = X_WO X_OH")
pipeline.upper_body(ctx, handle, cand)
assert(cand.body.status == "solved" or cand.body.status == "unreachable", "upper body status " .. cand.body.status)
raises(function() pipeline.refine(ctx, handle, cand, { pinky = { 0, 0, 0 } }) end, "unknown finger 'pinky'")
-- a solver that fails (one iteration allowed) is reported as a failed refinement, and the
-- candidate keeps its posture: never a "bad grasp"
local q_before = cand.q
local tip = ctx.hand:fk(cand.q, cand.X_OH).fingertips.index
local rf = pipeline.refine(ctx, handle, cand, { index = la.add(tip, { 0.01, 0.005, 0 }) }, { max_iterations = 1, collision = false })
assert(rf.status == "solver_failed", "refine with 1 iteration: " .. tostring(rf.status))
assert(not rf.adopted and cand.q == q_before, "a failed refinement changed the posture")
pipeline.close(ctx, handle, cand)
assert(cand.closed and #cand.q == 25, "closed posture")
local q = pipeline.quality(ctx, handle, cand)
assert(q.status == "ok" or q.status == "degenerate", "quality status " .. q.status)
-- no contacts is a degenerate grasp (epsilon 0), not a failure
local q0 = pipeline.quality(ctx, handle, cand, {})
assert(q0.status == "degenerate" and q0.epsilon == 0, "empty contacts")
raises(function() pipeline.hold(ctx, handle, cand, { tests = "some" }) end, "tests must be full, gravity or none")
local h = pipeline.hold(ctx, open, cand)
assert(h.status == "skipped" and h.reason:find("open"), "hold of an open mesh")
-- pooling hand shapes: the candidates of up to aligning_shapes shapes that align are carried;
-- every candidate comes from a pooled shape
local function shapes_of(opts)
  local pl = pipeline.plan(ctx, handle, opts)
  assert(pl.status == "ok", "plan on the handle: " .. tostring(pl.message))
  local set = {}
  for _, s in ipairs(pl.shapes) do set[s] = true end
  for _, c in ipairs(pl.candidates) do assert(set[c.shape], c.shape .. " is not a pooled shape") end
  return pl.shapes
end
assert(#shapes_of{ hold = "none", refine = false, aligning_shapes = 1 } == 1, "aligning_shapes = 1 pooled more")
assert(#shapes_of{ hold = "none", refine = false, aligning_shapes = 2 } == 2, "aligning_shapes = 2: not two shapes")

-- validity: a seated, closed wrap of the handle is force closure, touches with the palm, the
-- thumb and the fingers and overlaps by at most 1 mm; the same hand pushed 4 mm into the
-- handle (a grasp that would hold only through the overlap) is invalid and says where
local wrap = pipeline.candidate(ctx, handle, "small_diameter", kept.alignments[1], 1)
pipeline.seat(ctx, handle, wrap)
pipeline.close(ctx, handle, wrap)
pipeline.clear_overlap(ctx, handle, wrap)
pipeline.quality(ctx, handle, wrap)
local v = pipeline.validate(ctx, handle, wrap)
assert(v.penetration <= 0.001, ("seated wrap overlaps by %.2f mm"):format(v.penetration * 1000))
assert(v.touching.palm >= 1 and v.touching.thumb >= 1, "seated wrap: palm and thumb touch")
local pushed = {}
for k, x in pairs(wrap) do pushed[k] = x end
pushed.reasons = {}
pushed.X_OH = la.mul(wrap.X_OH, la.translation{ 0, 0, -0.004 })
local pv = pipeline.validate(ctx, handle, pushed)
assert(not pv.valid and pv.penetration > 0.003, "the pushed-in hand is not invalid")
local said = false
for _, r in ipairs(pv.reasons) do said = said or r:find("^penetration %d") ~= nil end
assert(said, "no penetration reason: " .. table.concat(pv.reasons, "; "))
-- a candidate that is not force closure, or whose hold test dropped it, says so
local loose = {}
for k, x in pairs(wrap) do loose[k] = x end
loose.quality = { force_closure = false, epsilon = 0 }
loose.hold = { status = "ok", settled = true, gravity = { ["gravity -z"] = true, ["gravity +y"] = false } }
local lv = pipeline.validate(ctx, handle, loose)
assert(table.concat(lv.reasons, ";"):find("not force closure", 1, true), "force closure reason")
assert(table.concat(lv.reasons, ";"):find("drops under gravity +y", 1, true), "gravity reason")
assert(pipeline.candidate_status(loose) == "rejected" or pipeline.candidate_status(loose) == "invalid", "status of loose")
-- human finger postures: a swan neck, a DIP far beyond its PIP, a finger curled to its limit
-- in the air are named
local function posture(set)
  local c = { shape = "small_diameter", q = ctx.hand:set(wrap.q, set) }
  return table.concat(pipeline.posture_reasons(ctx, c, { index = true, middle = true, ring = true, little = true, thumb = true }), "; ")
end
assert(posture{ index_pip_flexion = math.rad(5), index_dip_flexion = math.rad(45) }:find("index finger swan neck"), "swan neck")
assert(posture{ middle_pip_flexion = math.rad(30), middle_dip_flexion = math.rad(60) }:find("middle finger DIP/PIP 2.00"), "DIP/PIP")
assert(posture{ index_pip_flexion = math.rad(45), index_dip_flexion = math.rad(30) } == "", "a human posture flagged")
local air = table.concat(pipeline.posture_reasons(ctx, { shape = "small_diameter",
  q = ctx.hand:set(wrap.q, { ring_pip_flexion = math.rad(100), ring_dip_flexion = math.rad(90) }) }, { thumb = true }), "; ")
assert(air:find("ring pip flexion at its limit", 1, true), "limit without touching: " .. air)
-- the human prior: a 40 mm handle suits the small wrap better than the large one
assert(pipeline.prior(ctx, handle, "small_diameter", 0.04) > pipeline.prior(ctx, handle, "large_diameter", 0.04), "prior")
-- and falls linearly outside the shape's sizes: small_diameter is for 20-45 mm; 15% above is
-- 0.75, 30% 0.5, 60% and more 0
local function near(a, b) return math.abs(a - b) < 1e-9 end
assert(near(pipeline.prior(ctx, handle, "small_diameter", 0.045 * 1.15), 0.75), "prior 15% off")
assert(near(pipeline.prior(ctx, handle, "small_diameter", 0.045 * 1.3), 0.5), "prior 30% off")
assert(pipeline.prior(ctx, handle, "small_diameter", 0.045 * 1.7) == 0, "prior 70% off")
-- a region's form: the samples within 10 mm of the middle of the 40 mm handle's wall span the
-- wall's arc, not the whole 140 mm handle
local rf = assert(pipeline.region_form(handle, { 0.02, 0, 0 }, 0.01))
assert(rf.extents[3] <= 0.0201 and rf.extents[3] > 0.015, "region extents " .. rf.extents[3])
assert(pipeline.region_form(handle, { 1, 1, 1 }, 0.01) == nil, "an empty region has a form")
-- one friction: the quality's cone is the object's friction
assert(wrap.quality.mu == handle.friction, "quality friction")
-- a region: poses outside it are dropped
local far = pipeline.plan(ctx, handle, { hold = "none", refine = false, near = { 1, 1, 1 }, radius = 0.01 })
assert(far.status == "no_alignment" and far.message:find("in the region", 1, true), "region: " .. tostring(far.message))
raises(function() pipeline.plan(ctx, handle, { near = { 0, 0, 0 } }) end, "near and radius go together")
-- a fine mesh is planned on a simplified copy, said in the warnings; simplify = false keeps it
local fine = graspsim.mesh.sphere{ radius = 0.03, subdivisions = 7 }
local fo = assert(pipeline.object(ctx, fine))
assert(fo.simplified and fo.info.num_triangles <= 50000 and fo.simplified.triangles_before > 300000, "not simplified")
assert(table.concat(fo.warnings, " "):find("simplified copy", 1, true), "no warning of the simplification")
local kept = assert(pipeline.object(ctx, fine, { simplify = false }))
assert(not kept.simplified and kept.info.num_triangles > 300000, "simplify = false simplified")
-- the bound option fields (lua_util read_options): a wrong type and an unknown key are named
raises(function() graspsim.physics.hold(ctx.hand, handle.mesh, wrap.q, { threads = "x" }) end, "option 'threads'")
raises(function() graspsim.physics.hold(ctx.hand, handle.mesh, wrap.q, { no_such = 1 }) end, "unknown option 'no_such'")
raises(function() graspsim.physics.close(ctx.hand, handle.mesh, { max_step_deg = true }) end, "option 'max_step_deg'")
raises(function() handle.mesh:simplify{ max_triangles = 2.5 } end, "max_triangles")
print("pipeline api ok")
LUA
"$exe" run "$out/api.lua" || { echo "FAIL: pipeline api" >&2; exit 1; }
echo ok
