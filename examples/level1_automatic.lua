-- Level 1 of the thesis's Table 3.1, automatic: the system picks the hand shape (the best shape
-- match), the wrist pose (the alignment groups, filtered by the upper body) and the fingertip
-- targets, then closes the hand, rates the grasp and tests it in physics. This is what
-- `graspsim plan` does, written out stage by stage so that you can copy it and change a stage.
--
-- Run: graspsim run examples/level1_automatic.lua [MESH] [--out DIR] [--units mm]
local args = require "graspsim.args"
local pipeline = require "graspsim.pipeline"
local opt, rest = args.parse({...}, { out = "string", units = "string" })
local out = opt.out or "out/examples/level1"

-- the person: a 50th-percentile male's right hand on a 1.75 m body
local ctx = pipeline.setup{ side = "right", preset = "male50", stature = 1.75, seed = 1 }

-- the object: a mesh file, or a 66 x 115 mm can; it is placed in front of the right shoulder
local object = assert(pipeline.object(ctx, rest[1] or graspsim.mesh.cylinder{ radius = 0.033, height = 0.115 },
  { units = rest[1] and opt.units or nil }))

-- 1. shape matching: every hand shape of the database against the object (Eq. 4.2-4.3)
local match = pipeline.match(ctx, object, { count = 1000 })
for i = 1, 3 do
  local r = match.ranking[i]
  print(("shape %d: %-16s score %.3f (%s)"):format(i, r.name, r.score, r.kind))
end

-- 2. alignment: the best-ranked power or precision shape that fits the surface somewhere
local aligned
for _, r in ipairs(match.ranking) do
  if r.kind ~= "non-prehensile" then
    aligned = pipeline.align(ctx, object, r.name)
    print(("align %-16s %d poses"):format(r.name, #aligned.alignments))
    if #aligned.alignments > 0 then break end
  end
end
assert(aligned and #aligned.alignments > 0, "no hand shape aligns with this object")

-- 3. clustering: 12 groups of similar wrist poses, one real pose (the medoid) each
local clusters = pipeline.cluster(ctx, aligned, { k = 12 })

-- 4. the upper body for each group: unreachable wrist poses are rejected, awkward ones ranked down
local cands = {}
for _, g in ipairs(clusters.groups) do
  local c = pipeline.candidate(ctx, object, aligned.shape, aligned.alignments[g.medoid], g.size)
  pipeline.upper_body(ctx, object, c)
  if #c.reasons == 0 then cands[#cands + 1] = c end
end
table.sort(cands, function(a, b) return a.body.comfort.discomfort < b.body.comfort.discomfort end)
print(("%d of %d wrist poses are reachable"):format(#cands, #clusters.groups))
assert(#cands > 0, "the upper body reaches none of the wrist poses")

-- 5-9. for the two most comfortable: fingertip refinement, the palm on the surface, closing,
-- quality, hold test and the validity check (ok only for a real grasp, docs/validity.md)
local best = {}
for i = 1, math.min(2, #cands) do
  local c = cands[i]
  pipeline.refine(ctx, object, c)      -- the system picks the nearest surface points as targets
  pipeline.seat(ctx, object, c)        -- the palm just touching, never inside
  pipeline.close(ctx, object, c)       -- flex the fingers until each link touches
  pipeline.clear_overlap(ctx, object, c)  -- a hand still overlapping moves out and closes again
  pipeline.quality(ctx, object, c)     -- Ferrari-Canny epsilon from the contacts
  pipeline.hold(ctx, object, c, { tests = "gravity" })  -- gravity along the six axis directions
  pipeline.validate(ctx, object, c)
  c.rank, c.status = i, pipeline.candidate_status(c)
  print(("grasp %d: %s, comfort %.2f, %d contacts, epsilon %.4f, gravity held in %s/6 directions%s"):format(i,
    c.status, c.body.comfort.score, #c.closed.contacts, c.quality.epsilon, tostring(c.hold.gravity_held or "-"),
    #c.validity.reasons > 0 and (" (" .. table.concat(c.validity.reasons, "; ") .. ")") or ""))
  best[#best + 1] = c
end

-- the report: report.json, report.html and one picture per grasp
local valid = false
for _, c in ipairs(best) do valid = valid or c.status == "ok" or c.status == "awkward" end
local report = assert(pipeline.write_report(ctx, object, { candidates = best, times = {},
  status = valid and "ok" or "no_valid_grasp", match = match, aligned = {}, shape = aligned.shape }, out))
print(("report: %s (%d grasps)"):format(graspsim.path_join(out, "report.html"), #report.candidates))
