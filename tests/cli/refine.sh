#!/usr/bin/env bash
# the precision thumb opposes the fingers (pipeline.opposition_target): on a 60 mm ball the
# target lies on the surface, on the far side from the fingers' nearest surface points; the
# relaxed alignment pass finds a power wrap a person would use where only the light-tool grasp
# (prior 0) fits at the first threshold: the YCB drill's handle gets the small-diameter wrap;
# valid candidates rank by the human prior before comfort
set -u
exe=$1 out=$2
rm -rf "$out"
mkdir -p "$out"
fail() { echo "FAIL: $*" >&2; exit 1; }
cat >"$out/refine.lua" <<LUA
local pipeline = require "graspsim.pipeline"
local la = require "graspsim.linalg"
local ctx = pipeline.setup{}
local ball = assert(pipeline.object(ctx, graspsim.mesh.sphere{ radius = 0.03, subdivisions = 4 }))
local aligned = pipeline.align(ctx, ball, "precision_sphere")
assert(#aligned.alignments > 0, "precision_sphere does not align on the ball")
local cand = pipeline.candidate(ctx, ball, "precision_sphere", aligned.alignments[1])
local reach = pipeline.refine_defaults.reach
local target = assert(pipeline.opposition_target(ctx, ball, cand, { reach = reach }), "no opposition target")
assert(math.abs(la.norm(target) - 0.03) < 0.0015, ("the target is %.4f m from the centre"):format(la.norm(target)))
local tips = ctx.hand:fk(cand.q, cand.X_OH).fingertips
local c, n = { 0, 0, 0 }, 0
for _, f in ipairs { "index", "middle", "ring", "little" } do
  local d = ball.sampled:distance(tips[f])
  if math.abs(d.distance) <= reach then c, n = la.add(c, d.closest), n + 1 end
end
assert(n > 0, "no finger near the ball")
c = la.scale(c, 1 / n)
local cos = la.dot(la.unit(target), la.unit(c))
assert(cos < -0.9, ("the target is not opposite the fingers: cos %.3f"):format(cos))
print("opposition ok")
local drill = assert(pipeline.object(ctx, graspsim.path_join(graspsim.data_dir, "..", "shared", "meshes", "ycb_035_power_drill.obj")))
local plan = pipeline.plan(ctx, drill, { hold = "none", k = 1, near = { -0.006, 0, 0.024 }, radius = 0.03 })
assert(plan.candidates[1], "no candidate on the drill's handle")
assert(plan.candidates[1].shape == "small_diameter", "the drill's handle: " .. plan.candidates[1].shape)
local relaxed = false
for _, a in ipairs(plan.aligned) do
  if a.shape == "small_diameter" and a.distance_threshold > 0.008 and (a.kept or 0) > 0 then relaxed = true end
end
assert(relaxed, "the small-diameter wrap did not come from the relaxed pass")
print("relaxed pass ok")
-- valid candidates rank by the human prior before comfort: on the YCB mug the large-diameter
-- wraps (prior 1, awkward) come before the power-sphere ones (prior 0.5, comfortable)
local mug = assert(pipeline.object(ctx, graspsim.path_join(graspsim.data_dir, "..", "shared", "meshes", "ycb_025_mug.obj")))
local mp = pipeline.plan(ctx, mug, { hold = "none", k = 6 })
local last_prior, comfortable_below = math.huge, false
for _, c in ipairs(mp.candidates) do
  if c.status == "ok" or c.status == "awkward" then
    assert(c.prior <= last_prior, ("candidate %d (prior %s) ranks after one of prior %s"):format(c.rank, c.prior, last_prior))
    if c.status == "ok" and c.prior < mp.candidates[1].prior then comfortable_below = true end
    last_prior = c.prior
  end
end
assert(mp.candidates[1].status == "awkward" and comfortable_below,
  "expected an awkward candidate of a higher prior before a comfortable one: " .. mp.candidates[1].status)
print("ranking ok")
LUA
"$exe" run "$out/refine.lua" || fail "opposition or relaxed pass"
echo ok
