-- Checks the validity objects of bench/validity_objects.lua: the entries' fields (labels from
-- models/grasps.json, a reason citing Cutkosky), each mesh's topology before writing (valid
-- indices, no degenerate triangles, no duplicate or unused vertices, every edge used by exactly
-- two triangles in opposite directions, every shell of positive signed volume), then writes its
-- OBJ file, loads it with graspsim.mesh.load and checks: no warnings, closed (boundary_edges
-- == 0), positive volume within 3% of the analytic one, the expected extent, < 20k triangles.
-- Prints a table and exits 1 if any object fails.
-- Run: build/graspsim run bench/validity_objects_check.lua [--out DIR]   (default /tmp/validity_objects)
local args = require "graspsim.args"
local opt = args.parse({ ... }, { out = "string" }, "graspsim run bench/validity_objects_check.lua [--out DIR]")
local out = opt.out or "/tmp/validity_objects"
assert(graspsim.mkdir_p(out))

local here = (arg and arg[0] or ""):match("^(.*)/[^/]*$") or "."
local V = dofile(here .. "/validity_objects.lua")

local MAX_TRIANGLES = 20000
local VOLUME_TOLERANCE = 0.03

-- grasp shape names of the database
local grasp_names = {}
do
  local f = assert(io.open(graspsim.path_join(graspsim.data_dir, "models", "grasps.json")))
  local db = assert(graspsim.json_decode(f:read("a")))
  f:close()
  for _, g in ipairs(db.grasps) do grasp_names[g.name] = true end
end

local function fmt(x) return string.format("%.9g", math.abs(x) < 1e-15 and 0 or x) end

-- topology of a {vertices, triangles} mesh: a list of problems (empty when fine) and the
-- signed volumes of its shells (connected components)
local function topology(mesh)
  local problems = {}
  local function problem(s) if #problems < 5 then problems[#problems + 1] = s end end
  local nv = #mesh.vertices
  local seen, used = {}, {}
  for i, v in ipairs(mesh.vertices) do
    local key = fmt(v[1]) .. " " .. fmt(v[2]) .. " " .. fmt(v[3])
    if seen[key] then problem(("vertices %d and %d are both at %s"):format(seen[key], i, key)) end
    seen[key] = i
  end
  local edges = {}  -- directed edge "a b" -> triangle
  local parent = {}
  local function find(x)
    while parent[x] ~= x do
      parent[x] = parent[parent[x]]
      x = parent[x]
    end
    return x
  end
  for ti, t in ipairs(mesh.triangles) do
    parent[ti] = ti
    for k = 1, 3 do
      local a = t[k]
      if math.type(a) ~= "integer" or a < 1 or a > nv then problem(("triangle %d: bad index %s"):format(ti, tostring(a))) return problems, {} end
      used[a] = true
    end
    local a, b, c = mesh.vertices[t[1]], mesh.vertices[t[2]], mesh.vertices[t[3]]
    local u = { b[1] - a[1], b[2] - a[2], b[3] - a[3] }
    local w = { c[1] - a[1], c[2] - a[2], c[3] - a[3] }
    local n = { u[2] * w[3] - u[3] * w[2], u[3] * w[1] - u[1] * w[3], u[1] * w[2] - u[2] * w[1] }
    if t[1] == t[2] or t[2] == t[3] or t[1] == t[3] or n[1] == 0 and n[2] == 0 and n[3] == 0 then
      problem(("triangle %d is degenerate"):format(ti))
    end
    for k = 1, 3 do
      local key = t[k] .. " " .. t[k % 3 + 1]
      if edges[key] then problem(("edge %s is used twice in the same direction (triangles %d, %d)"):format(key, edges[key], ti)) end
      edges[key] = ti
    end
  end
  for key, ti in pairs(edges) do
    local a, b = key:match("(%d+) (%d+)")
    local other = edges[b .. " " .. a]
    if not other then
      problem(("edge %s of triangle %d has no opposite edge (open or inconsistent winding)"):format(key, ti))
    else
      local ra, rb = find(ti), find(other)
      if ra ~= rb then parent[ra] = rb end
    end
  end
  for i = 1, nv do if not used[i] then problem(("vertex %d is unused"):format(i)) break end end
  local shells, order = {}, {}
  for ti, t in ipairs(mesh.triangles) do
    local r = find(ti)
    if not shells[r] then shells[r] = 0; order[#order + 1] = r end
    local a, b, c = mesh.vertices[t[1]], mesh.vertices[t[2]], mesh.vertices[t[3]]
    shells[r] = shells[r] + (a[1] * (b[2] * c[3] - b[3] * c[2]) + a[2] * (b[3] * c[1] - b[1] * c[3])
      + a[3] * (b[1] * c[2] - b[2] * c[1])) / 6
  end
  local volumes = {}
  for i, r in ipairs(order) do
    volumes[i] = shells[r]
    if shells[r] <= 0 then problem(("shell %d has signed volume %g <= 0"):format(i, shells[r])) end
  end
  return problems, volumes
end

local list = V.list()
local failures, names, holdouts = {}, {}, 0
local function fail(name, msg) failures[#failures + 1] = name .. ": " .. msg end

if #list < 18 then fail("list", ("only %d objects, at least 18 expected"):format(#list)) end

print(("%-18s %-4s %7s %6s  %-22s %10s %10s %6s  %-6s %s"):format("name", "hold", "tris", "shells",
  "extent mm (x y z)", "vol cm3", "expect cm3", "dV %", "closed", "labels"))
for _, o in ipairs(list) do
  local name = tostring(o.name)
  -- the entry's fields
  if names[name] then fail(name, "duplicate name") end
  names[name] = true
  if type(o.kind_of_object) ~= "string" then fail(name, "kind_of_object missing") end
  if type(o.make) ~= "function" then fail(name, "make is not a function") end
  if type(o.extent_mm) ~= "table" or #o.extent_mm ~= 3 then fail(name, "extent_mm is not {x, y, z}") end
  if type(o.reason) ~= "string" or not o.reason:find("Cutkosky") then fail(name, "reason does not cite Cutkosky") end
  if type(o.holdout) ~= "boolean" then fail(name, "holdout is not a boolean") end
  if o.holdout then holdouts = holdouts + 1 end
  if type(o.labels) ~= "table" or #o.labels == 0 then fail(name, "no labels") end
  local label_seen = {}
  for _, l in ipairs(o.labels or {}) do
    if not grasp_names[l] then fail(name, "label '" .. tostring(l) .. "' is not a grasp in models/grasps.json") end
    if label_seen[l] then fail(name, "label '" .. l .. "' twice") end
    label_seen[l] = true
  end

  -- the mesh before writing
  local mesh = o.make()
  local problems, shells = topology(mesh)
  for _, p in ipairs(problems) do fail(name, p) end

  -- written and loaded
  local path = graspsim.path_join(out, name .. ".obj")
  assert(V.write(o, path, mesh))
  local m, warnings = graspsim.mesh.load(path, { scale = 1 })
  local info
  if not m then
    fail(name, "load failed: " .. tostring(warnings))
  else
    info = m:info()
    for _, w in ipairs(warnings) do fail(name, "load warning: " .. w) end
    if info.boundary_edges ~= 0 or not info.closed then fail(name, ("open: %d boundary edges"):format(info.boundary_edges)) end
    if info.num_triangles ~= #mesh.triangles then fail(name, ("loaded %d triangles of %d"):format(info.num_triangles, #mesh.triangles)) end
    if info.num_triangles > MAX_TRIANGLES then fail(name, ("%d triangles > %d"):format(info.num_triangles, MAX_TRIANGLES)) end
    if not (info.volume > 0) then fail(name, ("volume %g <= 0"):format(info.volume)) end
    if o.volume_m3 and math.abs(info.volume / o.volume_m3 - 1) > VOLUME_TOLERANCE then
      fail(name, ("volume %.3f cm3 is %.1f%% off the analytic %.3f cm3"):format(info.volume * 1e6,
        100 * (info.volume / o.volume_m3 - 1), o.volume_m3 * 1e6))
    end
    for k = 1, 3 do
      local got = (info.bbox_max[k] - info.bbox_min[k]) * 1000
      local want = o.extent_mm[k]
      if math.abs(got - want) > math.max(0.2, 0.005 * want) then
        fail(name, ("extent %s %.2f mm, expected %.2f mm"):format(("xyz"):sub(k, k), got, want))
      end
      if math.abs(info.bbox_max[k] + info.bbox_min[k]) > 1e-6 then fail(name, "bounding box not centred on the origin") end
    end
  end
  local ext = info and ("%.1f %.1f %.1f"):format((info.bbox_max[1] - info.bbox_min[1]) * 1000,
    (info.bbox_max[2] - info.bbox_min[2]) * 1000, (info.bbox_max[3] - info.bbox_min[3]) * 1000) or "-"
  print(("%-18s %-4s %7d %6d  %-22s %10.3f %10.3f %6.2f  %-6s %s"):format(name, o.holdout and "yes" or "", #mesh.triangles, #shells, ext,
    info and info.volume * 1e6 or 0 / 0, (o.volume_m3 or 0 / 0) * 1e6,
    info and o.volume_m3 and 100 * (info.volume / o.volume_m3 - 1) or 0 / 0,
    tostring(info and info.closed and info.boundary_edges == 0), table.concat(o.labels or {}, ",")))
end

print(("%d objects (%d holdout), OBJ files in %s"):format(#list, holdouts, out))
if holdouts < #list // 4 or holdouts > #list // 2 then
  fail("list", ("%d holdout objects of %d: about a third expected"):format(holdouts, #list))
end
if #failures > 0 then
  io.stderr:write(("%d problem(s):\n"):format(#failures))
  for _, f in ipairs(failures) do io.stderr:write("  " .. f .. "\n") end
  os.exit(1)
end
print("all objects ok")
