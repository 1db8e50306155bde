-- The automatic planner (graspsim plan) on three real scanned objects from the YCB set: the mug,
-- the hammer and the power drill (../shared/meshes, CC BY 4.0, B. Calli et al.).
-- Run: graspsim run worlds/plan_ycb.lua [--out DIR] [--only NAME]
-- Asserts per object: the plan finds a valid grasp; the best candidate is valid (force closure,
-- no collider deeper than 1 mm, at least 3 links touching), its hold test ran and held all 6
-- gravity directions; the report (JSON, HTML, PNGs) is written. Prints the per-stage times.
local args = require "graspsim.args"
local pipeline = require "graspsim.pipeline"
local opt = args.parse({...}, { out = "string", only = "string" })
local out = opt.out or "out/worlds/plan_ycb"
local meshes = graspsim.path_join(graspsim.data_dir, "..", "shared", "meshes")

local ctx = pipeline.setup{ seed = 1 }
local failures = {}
-- the drill is planned on its handle (the region of the mesh frame the user names, as
-- `graspsim plan --near X,Y,Z --radius R` does): a person takes a drill by its handle
local region = { ycb_035_power_drill = { near = { -0.006, 0.0, 0.024 }, radius = 0.03 } }
for _, name in ipairs { "ycb_025_mug", "ycb_048_hammer", "ycb_035_power_drill" } do
  if not opt.only or opt.only == name then
    local object = assert(pipeline.object(ctx, graspsim.path_join(meshes, name .. ".obj")))
    local r = region[name] or {}
    local plan = pipeline.plan(ctx, object, { k = 4, hold = "gravity", near = r.near, radius = r.radius })
    local dir = graspsim.path_join(out, name)
    local report = assert(pipeline.write_report(ctx, object, plan, dir, { size = 400 }))
    local t = report.times_ms
    print(("%-20s %-20s shape %-16s %d candidates; times ms: match %.0f align %.0f upper body %.0f contact %.0f hold %.0f total %.0f")
      :format(name, plan.status, tostring(plan.candidates[1] and plan.candidates[1].shape), #plan.candidates, t.match, t.align,
        t.upper_body, t.contact, t.hold, t.total))
    local function check(cond, msg) if not cond then failures[#failures + 1] = name .. ": " .. msg end return cond end
    if check(plan.status == "ok", tostring(plan.message)) then
      local best = plan.candidates[1]
      print(("  best: %s, comfort %.2f, %d links touch, epsilon %.4f, gravity held %s/6"):format(best.status,
        best.body.comfort.score, best.closed.touching_links, best.quality.epsilon, tostring(best.hold.gravity_held)))
      check(best.closed.touching_links >= 3, ("the best grasp touches with %d links"):format(best.closed.touching_links))
      check(best.quality.status == "ok", "quality " .. best.quality.status)
      check(best.status == "ok" or best.status == "awkward", "the best candidate is " .. best.status)
      check(best.quality.force_closure == true, "the best candidate is not force closure")
      check(best.validity.penetration <= 0.001, ("penetration %.2f mm"):format(best.validity.penetration * 1000))
      check(best.hold.status == "ok", "the hold test did not run: " .. tostring(best.hold.reason))
      check(best.hold.gravity_held == 6, ("gravity held %s/6"):format(tostring(best.hold.gravity_held)))
      check(io.open(graspsim.path_join(dir, "candidate_1.png")) ~= nil, "no candidate image")
      check(io.open(graspsim.path_join(dir, "report.html")) ~= nil, "no report.html")
    end
  end
end
for _, f in ipairs(failures) do io.stderr:write("plan_ycb: " .. f .. "\n") end
assert(#failures == 0, #failures .. " checks failed")
print("plan_ycb: ok")
