-- graspsim plan speed (issue 7 item 5: the YCB mug end to end <= 2 s of wall time after the
-- build). Runs `graspsim plan` as a user does (a fresh process each time) on the YCB mug,
-- hammer and power drill, N times each, and prints the median wall time, the median per-stage
-- times from report.json, and the same plan without the hold test and the pictures as the
-- baseline of the same run (what the physics and the rendering cost).
-- Run: build/graspsim run bench/plan_speed.lua [--repeat N] [--out DIR]
local args = require "graspsim.args"
local pipeline = require "graspsim.pipeline"
local opt = args.parse({...}, { ["repeat"] = "integer", out = "string" })
local reps = opt["repeat"] or 3
local out = opt.out or "out/bench/plan_speed"
local meshes = graspsim.path_join(graspsim.data_dir, "..", "shared", "meshes")
assert(graspsim.mkdir_p(out))

local median = require("graspsim.stats").median

local stages = { "match", "align", "cluster", "upper_body", "contact", "quality", "hold", "render" }
local function run(mesh, extra)
  local dir = graspsim.path_join(out, mesh)
  local argv = { graspsim.executable, "plan", graspsim.path_join(meshes, mesh .. ".obj"), "--out", dir, "--quiet" }
  for _, a in ipairs(extra) do argv[#argv + 1] = a end
  local t0 = graspsim.clock()
  local pid = assert(graspsim.process.spawn(argv, { stdout = dir .. ".stdout", stderr = dir .. ".stderr" }))
  local st = assert(graspsim.process.wait(pid))
  local wall = graspsim.clock() - t0
  assert(st.code == 0 or st.code == 1, mesh .. ": graspsim plan exited with " .. st.code)
  local f = assert(io.open(graspsim.path_join(dir, "report.json")))
  local r = assert(graspsim.json_decode(f:read("a")))
  f:close()
  pipeline.remove_tree(dir)
  return wall, r.times_ms
end

print(("graspsim plan, median of %d runs per row, wall s (stages in ms from report.json)"):format(reps))
local head = ("%-20s %-10s %7s"):format("mesh", "variant", "wall s")
for _, s in ipairs(stages) do head = head .. (" %8s"):format(s:sub(1, 8)) end
print(head)
local result = {}
for _, mesh in ipairs { "ycb_025_mug", "ycb_048_hammer", "ycb_035_power_drill" } do
  for _, variant in ipairs { { "full", {} }, { "baseline", { "--hold", "none", "--no-images" } } } do
    local walls, per = {}, {}
    for _ = 1, reps do
      local w, t = run(mesh, variant[2])
      walls[#walls + 1] = w
      for _, s in ipairs(stages) do
        per[s] = per[s] or {}
        per[s][#per[s] + 1] = type(t[s]) == "number" and t[s] or 0
      end
    end
    local line = ("%-20s %-10s %7.2f"):format(mesh, variant[1], median(walls))
    for _, s in ipairs(stages) do line = line .. (" %8.0f"):format(median(per[s])) end
    print(line)
    result[mesh .. variant[1]] = median(walls)
  end
end
local mug = result["ycb_025_mugfull"]
print(("ycb_025_mug end to end: %.2f s, target 2 s: %s; hold test and pictures: %.0f%% of it"):format(mug,
  mug <= 2 and "met" or "NOT MET", 100 * (mug - result["ycb_025_mugbaseline"]) / mug))
