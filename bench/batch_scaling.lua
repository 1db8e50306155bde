-- Batch scaling benchmark (issue 7 item 5): `graspsim batch` over a mesh list with 1 process
-- and with every processor, in the same run, and the speed-up against the ideal (linear).
-- Run: build/graspsim run bench/batch_scaling.lua [LIST] [--out DIR] [--hold none|gravity|full]
--      [--repeat N]
-- LIST defaults to examples/shared_meshes.list (the 27 meshes of ../shared/meshes). Each run
-- starts from an empty output folder, so nothing is skipped. Prints a table of wall times,
-- objects per second and the speed-up; medians over --repeat runs (default 1). Before that, the
-- machine's ceiling: one plan alone against as many copies at once as there are processors.
local args = require "graspsim.args"
local opt, rest = args.parse({...}, { out = "string", hold = "string", ["repeat"] = "integer", k = "integer" })
local list = rest[1] or graspsim.path_join(graspsim.data_dir, "examples", "shared_meshes.list")
local out = opt.out or "out/bench/batch_scaling"
local hold = opt.hold or "none"
local reps = opt["repeat"] or 1
local ncpu = graspsim.process.cpu_count()
local pipeline = require "graspsim.pipeline"

local function run(jobs, rep)
  local dir = graspsim.path_join(out, ("jobs%d_run%d"):format(jobs, rep))
  pipeline.remove_tree(dir)
  -- one process per plan (--workers 1): the scaling with processes, not within a plan
  local argv = { graspsim.executable, "batch", list, "--out", dir, "--jobs", tostring(jobs), "--hold", hold, "--no-images",
    "--workers", "1" }
  if opt.k then argv[#argv + 1] = "--k" argv[#argv + 1] = tostring(opt.k) end
  assert(graspsim.mkdir_p(out))
  local t0 = graspsim.clock()
  local pid = assert(graspsim.process.spawn(argv, { stdout = dir .. ".stdout", stderr = dir .. ".stderr" }))
  local st = assert(graspsim.process.wait(pid))
  local wall = graspsim.clock() - t0
  local n = 0
  local f = io.open(graspsim.path_join(dir, "results.jsonl"))
  if f then for _ in f:lines() do n = n + 1 end f:close() end
  return wall, n, st.code
end

local median = require("graspsim.stats").median

local rows = {}
for _, jobs in ipairs(ncpu > 1 and { 1, ncpu } or { 1 }) do
  local walls, n = {}, 0
  for rep = 1, reps do
    local w, count = run(jobs, rep)
    walls[#walls + 1] = w
    n = count
  end
  rows[#rows + 1] = { jobs = jobs, wall = median(walls), n = n }
end
-- the machine's own ceiling: the same single plan run alone, then as `ncpu` copies at once.
-- On shared virtual processors two CPU-bound processes each run slower than one alone, so
-- this, not `ncpu`, is the most any batch can gain here.
local function first_mesh()
  local base = list:match("^(.*)/[^/]*$") or "."
  for line in io.lines(list) do
    local path, scale = line:match("^%s*([^#%s]%S*)%s+(%S+)")
    if path then return graspsim.path_join(base, path), scale end
  end
end
local function ceiling(copies, rep)
  local mesh, scale = first_mesh()
  local pids = {}
  local t0 = graspsim.clock()
  for c = 1, copies do
    local dir = graspsim.path_join(out, ("ceiling%d_%d_%d"):format(copies, rep, c))
    pipeline.remove_tree(dir)
    local argv = { graspsim.executable, "plan", mesh, "--scale", scale, "--out", dir, "--hold", hold,
                   "--no-images", "--quiet", "--workers", "1" }
    pids[c] = assert(graspsim.process.spawn(argv, { stdout = dir .. ".stdout", stderr = dir .. ".stderr" }))
  end
  for _, pid in ipairs(pids) do assert(graspsim.process.wait(pid)) end
  return graspsim.clock() - t0
end
local ceiling_speedup
if ncpu > 1 then
  local one, many = {}, {}
  for rep = 1, math.max(reps, 3) do
    one[#one + 1] = ceiling(1, rep)
    many[#many + 1] = ceiling(ncpu, rep)
  end
  ceiling_speedup = ncpu * median(one) / median(many)
  print(("machine ceiling: one plan alone %.2f s, %d copies at once %.2f s -> %d processes give %.2fx the throughput of one (median of %d)")
    :format(median(one), ncpu, median(many), ncpu, ceiling_speedup, #one))
end

print(("batch scaling: %s, hold %s, %d processor(s), median of %d run(s)"):format(list, hold, ncpu, reps))
print(("%-9s %-8s %-10s %-12s %-9s %-9s"):format("processes", "objects", "wall s", "objects/s", "speed-up", "ideal"))
for _, r in ipairs(rows) do
  print(("%-9d %-8d %-10.1f %-12.2f %-9.2f %-9.2f"):format(r.jobs, r.n, r.wall, r.n / r.wall, rows[1].wall / r.wall, r.jobs))
end
if #rows > 1 then
  local speedup = rows[1].wall / rows[2].wall
  print(("parallel efficiency with %d processes: %.0f%% of linear, %.0f%% of the machine ceiling (%.2fx)")
    :format(rows[2].jobs, 100 * speedup / rows[2].jobs, 100 * speedup / ceiling_speedup, ceiling_speedup))
end
