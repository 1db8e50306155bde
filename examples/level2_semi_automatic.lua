-- Level 2 of the thesis's Table 3.1, semi-automatic: the script (the user) chooses the hand
-- shape from the database, looks at the n alignments the system proposes and chooses one, and
-- picks the fingertip targets; the system solves the finger posture and rates the grasp.
--
-- Run: graspsim run examples/level2_semi_automatic.lua [--shape NAME] [--group I] [--out DIR]
local args = require "graspsim.args"
local pipeline = require "graspsim.pipeline"
local la = require "graspsim.linalg"
local opt = args.parse({...}, { shape = "string", group = "integer", out = "string" })
local out = opt.out or "out/examples/level2"
assert(graspsim.mkdir_p(out))

local ctx = pipeline.setup{ seed = 1 }
-- a tool handle: 20 mm radius, 140 mm long, upright in front of the right shoulder
local object = assert(pipeline.object(ctx, graspsim.mesh.cylinder{ radius = 0.02, height = 0.14, name = "handle" }))

-- the user's choice of hand shape (see `graspsim grasps` for the database's contact sheet)
local shape = opt.shape or "small_diameter"
local g = ctx.db:grasp(shape)
assert(g, "no hand shape '" .. shape .. "' in the database")
local aligned = pipeline.align(ctx, object, shape)
assert(#aligned.alignments > 0, shape .. " does not align with the handle")

-- the system proposes n = 4 alignments (group medoids); render them for the user
local clusters = pipeline.cluster(ctx, aligned, { k = 4 })
local proposals, tiles, labels = {}, {}, {}
for i, grp in ipairs(clusters.groups) do
  local c = pipeline.candidate(ctx, object, shape, aligned.alignments[grp.medoid], grp.size)
  pipeline.upper_body(ctx, object, c)
  proposals[i] = c
  tiles[i] = graspsim.path_join(out, ("proposal_%d.png"):format(i))
  assert(pipeline.render(ctx, object, c, tiles[i], { width = 360, height = 360 }))
  labels[i] = ("%d: %s, comfort %.2f%s"):format(i, c.body.status, c.body.comfort.score, c.awkward and " (awkward)" or "")
  print(labels[i])
end
assert(graspsim.image.contact_sheet(graspsim.path_join(out, "proposals.png"), tiles, labels, 2))

-- the user picks one (here: --group, or the first reachable one)
local chosen = proposals[opt.group or 1]
if not opt.group then
  for _, c in ipairs(proposals) do if #c.reasons == 0 then chosen = c break end end
end
assert(chosen, "no proposal " .. tostring(opt.group))

-- the user picks fingertip targets on the surface: the thumb and index tips on the handle's
-- surface points nearest to where they are now, the thumb 1 cm further up the handle
local tips = ctx.hand:fk(chosen.q, chosen.X_OH).fingertips
local up = { 0, 0, 0.01 }
local targets = {
  thumb = object.sampled:distance(la.add(tips.thumb, up)).closest,
  index = object.sampled:distance(tips.index).closest,
}
local refine = pipeline.refine(ctx, object, chosen, targets)
print(("finger posture: %s, worst residual %.2f mm, adopted %s"):format(refine.status,
  (refine.max_residual or 0) * 1000, tostring(refine.adopted)))

-- the grasp with the chosen posture; closing the remaining fingers and the quality
pipeline.seat(ctx, object, chosen)   -- the palm just touching, never inside
pipeline.close(ctx, object, chosen, { fingers = { "middle", "ring", "little" } })
local q = pipeline.quality(ctx, object, chosen)
print(("quality: %s, epsilon %.4f, force closure %s, %d contacts"):format(q.status, q.epsilon, tostring(q.force_closure), q.contacts))
-- the validity check decides whether it is ok (docs/validity.md)
pipeline.validate(ctx, object, chosen)
chosen.rank, chosen.status = 1, pipeline.candidate_status(chosen)
print(("status: %s%s"):format(chosen.status, #chosen.validity.reasons > 0 and (" (" .. table.concat(chosen.validity.reasons, "; ") .. ")") or ""))
assert(pipeline.write_report(ctx, object, { candidates = { chosen }, times = {},
  status = (chosen.status == "ok" or chosen.status == "awkward") and "ok" or "no_valid_grasp", aligned = {}, shape = shape }, out))
print("report: " .. graspsim.path_join(out, "report.html"))
