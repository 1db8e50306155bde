-- Mesh resolution (issue 18 item 6): does a fine scan give the same kind of grasp as a coarse
-- mesh of the same object, within the plan's time target? Runs `graspsim plan` as a user does
-- (a fresh process, the default gravity hold and pictures) on a 60 mm sphere made at about 20k
-- and about 2M triangles (bench/validity_objects.lua's lathe) and prints, per resolution, the
-- best candidate's hand shape and status, the shapes of the valid candidates and the wall time;
-- then whether the best shapes agree and the time target (2 s) per resolution.
-- Run: build/graspsim run bench/resolution.lua [--out DIR]
local args = require "graspsim.args"
local opt = args.parse({...}, { out = "string" })
local out = opt.out or "out/bench/resolution"
assert(graspsim.mkdir_p(out))
local V = dofile(graspsim.path_join(graspsim.data_dir, "bench", "validity_objects.lua"))

-- rings x segments x 2 triangles
local rows = { { name = "sphere_20k", rings = 128, segments = 80 }, { name = "sphere_2m", rings = 1024, segments = 1024 } }
print(("%-12s %10s %-16s %-8s %8s  %s"):format("mesh", "triangles", "best shape", "status", "wall s", "valid candidates"))
local best = {}
for _, r in ipairs(rows) do
  local mesh = V.sphere(0.03, r.rings, r.segments)
  local path = graspsim.path_join(out, r.name .. ".obj")
  assert(graspsim.write_file_atomic(path, V.obj_text(mesh, r.name)))
  local dir = graspsim.path_join(out, r.name)
  local t0 = graspsim.clock()
  local pid = assert(graspsim.process.spawn({ graspsim.executable, "plan", path, "--out", dir, "--quiet" },
    { stdout = dir .. ".stdout", stderr = dir .. ".stderr" }))
  local st = assert(graspsim.process.wait(pid))
  local wall = graspsim.clock() - t0
  local f = assert(io.open(graspsim.path_join(dir, "report.json")), r.name .. ": no report (exit " .. st.code .. ")")
  local rep = assert(graspsim.json_decode(f:read("a")))
  f:close()
  local b = rep.candidates[1]
  local valid = {}
  for _, c in ipairs(rep.candidates) do
    if c.status == "ok" or c.status == "awkward" then valid[#valid + 1] = c.hand_shape end
  end
  best[#best + 1] = b and b.hand_shape or "-"
  r.wall = wall
  print(("%-12s %10d %-16s %-8s %8.2f  %s"):format(r.name, #mesh.triangles, b and b.hand_shape or "-",
    b and b.status or rep.status, wall, table.concat(valid, ", ")))
  os.remove(path)
end
print(("same kind of grasp: %s"):format(best[1] == best[2] and "yes" or "NO"))
for _, r in ipairs(rows) do
  print(("target %s <= 2 s wall: %.2f s %s"):format(r.name, r.wall, r.wall <= 2.0 and "MET" or "NOT MET"))
end
