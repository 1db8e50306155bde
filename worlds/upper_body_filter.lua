-- Thesis Fig. 4.7 (right): a hand pose that grasps the object well but twists the shoulder and
-- elbow into an awkward posture. The thesis noticed it by eye and asked for an upper-body
-- measure that filters such grasps; here the upper body is solved for every wrist pose and
-- the planner ranks the awkward ones down (or rejects them with reject_uncomfortable).
-- Run: graspsim run worlds/upper_body_filter.lua [--out DIR]
-- Asserts: among the grouped power-sphere poses on a ball in front of the right shoulder some
-- are comfortable and some awkward or unreachable; the planner's candidates come comfortable
-- first (within a human prior and kind); with reject_uncomfortable no awkward pose is kept as usable. Renders the best and the
-- worst posture side by side.
local args = require "graspsim.args"
local pipeline = require "graspsim.pipeline"
local opt = args.parse({...}, { out = "string" })
local out = opt.out or "out/worlds/upper_body_filter"
assert(graspsim.mkdir_p(out))

local ctx = pipeline.setup{ seed = 1 }
local ball = assert(pipeline.object(ctx, graspsim.mesh.sphere{ radius = 0.035, subdivisions = 4, name = "ball" }))
local aligned = pipeline.align(ctx, ball, "power_sphere")
assert(#aligned.alignments > 0, "power_sphere does not align on the ball")
local clusters = pipeline.cluster(ctx, aligned, { k = 12 })
local good, bad = {}, {}
for _, g in ipairs(clusters.groups) do
  local c = pipeline.candidate(ctx, ball, "power_sphere", aligned.alignments[g.medoid], g.size)
  pipeline.upper_body(ctx, ball, c)
  local ok = #c.reasons == 0 and not c.awkward
  print(("pose %2d: %-11s comfort %.2f discomfort %8.3g %s"):format(#good + #bad + 1, c.body.status,
    c.body.comfort.score, c.body.comfort.discomfort, ok and "comfortable" or (c.awkward or table.concat(c.reasons, "; "))))
  if ok then good[#good + 1] = c else bad[#bad + 1] = c end
end
print(("%d comfortable, %d awkward or unreachable"):format(#good, #bad))
assert(#good >= 1, "no comfortable pose among " .. #clusters.groups)
assert(#bad >= 1, "no awkward pose among " .. #clusters.groups .. ": nothing for the filter to do")

-- the planner puts comfortable candidates before awkward ones of the same human prior and kind
-- (the prior of the hand shape at the object's size ranks first, then power before precision:
-- issue 18)
local plan = pipeline.plan(ctx, ball, { k = 4, hold = "none", refine = false })
assert(plan.status == "ok", tostring(plan.message))
assert(plan.candidates[1].status == "ok", "the best candidate is " .. plan.candidates[1].status)
local seen_awkward = {}
for _, c in ipairs(plan.candidates) do
  local key = c.kind .. " " .. c.prior
  if c.status == "awkward" then seen_awkward[key] = true end
  assert(not (seen_awkward[key] and c.status == "ok"), "a comfortable candidate is ranked below an awkward one")
end
-- and with reject_uncomfortable, awkward ones are rejected
local strict = pipeline.plan(ctx, ball, { k = 4, hold = "none", refine = false, reject_uncomfortable = true })
for _, c in ipairs(strict.candidates) do
  assert(c.status ~= "awkward" and (c.status ~= "ok" or not c.awkward), "an awkward candidate passed the strict filter")
end

-- the most comfortable and the least comfortable reachable posture
table.sort(good, function(a, b) return a.body.comfort.discomfort < b.body.comfort.discomfort end)
local worst = bad[1]
for _, c in ipairs(bad) do
  if c.body.status == "solved" and (worst.body.status ~= "solved" or c.body.comfort.discomfort > worst.body.comfort.discomfort) then worst = c end
end
local files = { graspsim.path_join(out, "comfortable.png"), graspsim.path_join(out, "awkward.png") }
assert(pipeline.render(ctx, ball, good[1], files[1], { width = 360, height = 360 }))
assert(pipeline.render(ctx, ball, worst, files[2], { width = 360, height = 360 }))
assert(graspsim.image.contact_sheet(graspsim.path_join(out, "upper_body_filter.png"), files,
  { "kept: comfortable", "filtered: " .. (worst.awkward or table.concat(worst.reasons, "; ")):sub(1, 60) }, 1))
print("upper_body_filter: ok")
