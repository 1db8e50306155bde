-- Validity objects: everyday objects made procedurally (no external files) as closed triangle
-- meshes, for testing that the planner picks the grasp shapes a person would use. They span the
-- object sizes of Cutkosky's grasp taxonomy (pen, tool handles, cans, bottles, balls, lids,
-- cards, keys, boxes, a ring, a knob, a mug), each with the grasp shapes of
-- models/grasps.json (field `name`) a person would plausibly use to pick it up and hold it.
--
-- Where the labels come from: M. R. Cutkosky (1989), "On grasp choice, grasp models, and the
-- design of hands for manufacturing tasks", IEEE Transactions on Robotics and Automation 5(3),
-- 269-279: the taxonomy splits grasps by the task (power: force and stability; precision:
-- dexterity and sensitivity) and then by the object's shape (prismatic or circular) and size.
-- The label lists are our reading of it for each object, with the sizes of the database's
-- descriptions (e.g. large_diameter: "bottle or can, 80 mm diameter"); they are judgements, not
-- data from the paper. Objects with `holdout = true` (about a third, spread over the sizes) are
-- kept aside as a test set.
--
-- Units: metres (SI). Every object's bounding box is centred on the origin; objects with an
-- axis of symmetry have it along z. Surfaces are wound counter-clockwise seen from outside
-- (positive signed volume), have no duplicate vertices and are closed and manifold. Composite
-- objects (the mug) are several overlapping closed shells in one mesh (the planner's inside test
-- is a winding number); their signed volume is the sum of the shells' volumes.
--
--   local V = dofile("bench/validity_objects.lua")
--   for _, o in ipairs(V.list()) do assert(V.write(o, "/tmp/" .. o.name .. ".obj")) end
--
-- Entry fields: name, kind_of_object, make() -> mesh {vertices = {{x, y, z}...}, triangles =
-- {{a, b, c}...} (1-based)}, extent_mm = {x, y, z} (bounding box), volume_m3 (analytic volume of
-- the smooth solid; for several shells the sum of their volumes), labels, reason, holdout.
-- bench/validity_objects_check.lua writes, loads and checks them all.

local M = {}

local MM = 0.001
local SEGMENTS = 64    -- around every axis of revolution
local RINGS = 32       -- latitude bands of a sphere or ellipsoid (even: the equator is a ring)
local TUBE = 32        -- around the tube of a torus
local STEP = 5 * MM    -- longest edge along straight profile lines and box faces
local pi = math.pi

-- ------------------------------------------------------------------ mesh helpers

-- concatenates meshes (each a closed shell) into one mesh
function M.concat(...)
  local out = { vertices = {}, triangles = {} }
  for _, m in ipairs({ ... }) do
    local base = #out.vertices
    for _, v in ipairs(m.vertices) do out.vertices[#out.vertices + 1] = { v[1], v[2], v[3] } end
    for _, t in ipairs(m.triangles) do
      out.triangles[#out.triangles + 1] = { t[1] + base, t[2] + base, t[3] + base }
    end
  end
  return out
end

-- applies f(x, y, z) -> x, y, z to every vertex (f must be a rigid motion to keep the winding)
function M.map(mesh, f)
  for _, v in ipairs(mesh.vertices) do v[1], v[2], v[3] = f(v[1], v[2], v[3]) end
  return mesh
end

function M.translate(mesh, dx, dy, dz)
  return M.map(mesh, function(x, y, z) return x + dx, y + dy, z + dz end)
end

-- moves the mesh so that its bounding box is centred on the origin
function M.centre(mesh)
  local lo, hi = { math.huge, math.huge, math.huge }, { -math.huge, -math.huge, -math.huge }
  for _, v in ipairs(mesh.vertices) do
    for k = 1, 3 do
      lo[k] = math.min(lo[k], v[k])
      hi[k] = math.max(hi[k], v[k])
    end
  end
  return M.translate(mesh, -(lo[1] + hi[1]) / 2, -(lo[2] + hi[2]) / 2, -(lo[3] + hi[3]) / 2)
end

-- ------------------------------------------------------------------ profiles and the lathe

-- appends points on the straight line from the profile's last point to (r, z), no edge longer
-- than `step`; the end point is included, the start point not
local function line_to(profile, r, z, step)
  local r0, z0 = profile[#profile][1], profile[#profile][2]
  local n = math.max(1, math.ceil(math.sqrt((r - r0) ^ 2 + (z - z0) ^ 2) / (step or STEP) - 1e-9))
  for k = 1, n do
    local t = k / n
    profile[#profile + 1] = { r0 + (r - r0) * t, z0 + (z - z0) * t }
  end
  return profile
end

-- appends points on the elliptic arc (rx cos phi, zc + rz sin phi), phi from phi0 (exclusive)
-- to phi1 (inclusive) in n steps
local function arc_to(profile, rx, rz, zc, phi0, phi1, n)
  for k = 1, n do
    local phi = phi0 + (phi1 - phi0) * k / n
    profile[#profile + 1] = { rx * math.cos(phi), zc + rz * math.sin(phi) }
  end
  return profile
end

-- Surface of revolution about z from a profile {{r, z}, ...} running from a pole on the axis
-- (r = 0) up the outside to another pole (r = 0); the points between have r > 0. The two poles
-- are single vertices, the other points rings of `segments` vertices, so the lathe is one closed
-- shell. Walking the profile bottom to top with the solid on its left (towards the axis) gives
-- outward, counter-clockwise faces.
function M.lathe(profile, segments)
  segments = segments or SEGMENTS
  local n = #profile
  assert(n >= 3, "lathe: a profile needs two poles and at least one point between")
  assert(profile[1][1] == 0 and profile[n][1] == 0, "lathe: the profile must start and end on the axis")
  local vertices, triangles = {}, {}
  vertices[1] = { 0, 0, profile[1][2] }
  local cs, sn = {}, {}
  for j = 0, segments - 1 do
    local a = 2 * pi * j / segments
    cs[j], sn[j] = math.cos(a), math.sin(a)
  end
  for i = 2, n - 1 do
    local r, z = profile[i][1], profile[i][2]
    assert(r > 0, "lathe: profile point " .. i .. " lies on the axis")
    for j = 0, segments - 1 do vertices[#vertices + 1] = { r * cs[j], r * sn[j], z } end
  end
  local top = #vertices + 1
  vertices[top] = { 0, 0, profile[n][2] }
  local function ring(i, j) return 2 + (i - 2) * segments + (j % segments) end  -- profile point i >= 2
  for j = 0, segments - 1 do
    triangles[#triangles + 1] = { 1, ring(2, j + 1), ring(2, j) }
    for i = 2, n - 2 do
      local a, b, c, d = ring(i, j), ring(i, j + 1), ring(i + 1, j + 1), ring(i + 1, j)
      triangles[#triangles + 1] = { a, b, c }
      triangles[#triangles + 1] = { a, c, d }
    end
    triangles[#triangles + 1] = { ring(n - 1, j), ring(n - 1, j + 1), top }
  end
  return { vertices = vertices, triangles = triangles }
end

-- ------------------------------------------------------------------ primitives

-- solid cylinder with flat caps, axis z, base at z = 0
function M.cylinder(radius, height)
  local p = { { 0, 0 } }
  line_to(p, radius, 0)
  line_to(p, radius, height)
  line_to(p, 0, height)
  return M.lathe(p)
end

-- ellipsoid of revolution: radius `rxy` around z, half height `rz`, centred at the origin
function M.ellipsoid(rxy, rz, rings, segments)
  rings = rings or RINGS
  local p = { { 0, -rz } }
  arc_to(p, rxy, rz, 0, -pi / 2, pi / 2, rings)
  p[#p] = { 0, rz }  -- the top pole exactly on the axis
  return M.lathe(p, segments)
end

function M.sphere(radius, rings, segments) return M.ellipsoid(radius, radius, rings, segments) end

-- torus about z centred at the origin: `major` from the axis to the tube's centre line, `minor`
-- the tube's radius
function M.torus(major, minor, segments, tube)
  segments, tube = segments or SEGMENTS, tube or TUBE
  local vertices, triangles = {}, {}
  for i = 0, segments - 1 do
    local u = 2 * pi * i / segments
    for j = 0, tube - 1 do
      local v = 2 * pi * j / tube
      local rho = major + minor * math.cos(v)
      vertices[#vertices + 1] = { rho * math.cos(u), rho * math.sin(u), minor * math.sin(v) }
    end
  end
  local function at(i, j) return 1 + (i % segments) * tube + (j % tube) end
  for i = 0, segments - 1 do
    for j = 0, tube - 1 do
      local a, b, c, d = at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)
      triangles[#triangles + 1] = { a, b, c }
      triangles[#triangles + 1] = { a, c, d }
    end
  end
  return { vertices = vertices, triangles = triangles }
end

-- grid coordinates from -h to h: uniform with edges <= STEP, or with `round` > 0 finer bands
-- of width `round` at both ends, spaced so that the rounded edges get equal angular steps
local function axis_coords(h, round)
  local xs = {}
  if round > 0 then
    local band = 6
    local inner = h - round
    for k = band, 1, -1 do xs[#xs + 1] = -inner - round * math.tan(pi / 4 * k / band) end
    local n = math.max(1, math.ceil(2 * inner / STEP - 1e-9))
    for k = 0, n do xs[#xs + 1] = -inner + 2 * inner * k / n end
    for k = 1, band do xs[#xs + 1] = inner + round * math.tan(pi / 4 * k / band) end
    xs[1], xs[#xs] = -h, h
  else
    local n = math.max(1, math.ceil(2 * h / STEP - 1e-9))
    for k = 0, n do xs[k + 1] = -h + 2 * h * k / n end
  end
  return xs
end

-- box of size sx x sy x sz centred at the origin, faces gridded (edges <= STEP) so that the
-- surface is sampled evenly; `round` > 0 rounds all edges and corners with that radius
function M.box(sx, sy, sz, round)
  round = round or 0
  local half = { sx / 2, sy / 2, sz / 2 }
  assert(2 * round < math.min(sx, sy, sz), "box: rounding radius too large")
  local coords = { axis_coords(half[1], round), axis_coords(half[2], round), axis_coords(half[3], round) }
  local vertices, triangles, index = {}, {}, {}
  local function vertex(g)  -- g: grid indices {i, j, k}; shared grid points are one vertex
    local key = g[1] .. "," .. g[2] .. "," .. g[3]
    local id = index[key]
    if id then return id end
    local p = { coords[1][g[1]], coords[2][g[2]], coords[3][g[3]] }
    if round > 0 then  -- onto the rounded box: nearest point of the inner box plus `round` outward
      local q, d, len = {}, {}, 0
      for k = 1, 3 do
        local inner = half[k] - round
        q[k] = math.max(-inner, math.min(inner, p[k]))
        d[k] = p[k] - q[k]
        len = len + d[k] * d[k]
      end
      len = math.sqrt(len)
      for k = 1, 3 do p[k] = q[k] + round * d[k] / len end
    end
    id = #vertices + 1
    vertices[id] = p
    index[key] = id
    return id
  end
  for a = 1, 3 do
    local b, c = a % 3 + 1, (a + 1) % 3 + 1  -- (a, b, c) cyclic: e_b x e_c = e_a
    for _, side in ipairs({ 1, #coords[a] }) do
      local outward = side ~= 1
      for i = 1, #coords[b] - 1 do
        for j = 1, #coords[c] - 1 do
          local function g(di, dj)
            local t = {}
            t[a], t[b], t[c] = side, i + di, j + dj
            return vertex(t)
          end
          local p00, p10, p11, p01 = g(0, 0), g(1, 0), g(1, 1), g(0, 1)
          if outward then
            triangles[#triangles + 1] = { p00, p10, p11 }
            triangles[#triangles + 1] = { p00, p11, p01 }
          else
            triangles[#triangles + 1] = { p00, p11, p10 }
            triangles[#triangles + 1] = { p00, p01, p11 }
          end
        end
      end
    end
  end
  return { vertices = vertices, triangles = triangles }
end

-- ------------------------------------------------------------------ composite shapes

-- bottle: body radius rb up to zs, a rounded (cosine) shoulder to the neck radius rn at zn,
-- neck up to the height h; one lathe
local function bottle_profile(rb, zs, rn, zn, h)
  local p = { { 0, 0 } }
  line_to(p, rb, 0)
  line_to(p, rb, zs)
  local n = 24
  for k = 1, n do
    local t = k / n
    p[#p + 1] = { rn + (rb - rn) * (1 + math.cos(pi * t)) / 2, zs + (zn - zs) * t }
  end
  line_to(p, rn, h)
  line_to(p, 0, h)
  return p
end

local function bottle_volume(rb, zs, rn, zn, h)
  local a, b = rn + (rb - rn) / 2, (rb - rn) / 2  -- shoulder r(t) = a + b cos(pi t)
  return pi * (rb * rb * zs + (a * a + b * b / 2) * (zn - zs) + rn * rn * (h - zn))
end

-- drawer knob: a ball of radius rb on a stem of radius rs whose visible length (base to the
-- ball's lowest point) is ls; one lathe (the stem ends where it meets the ball)
local function knob_profile(rb, rs, ls)
  local zc = ls + rb
  local zj = zc - math.sqrt(rb * rb - rs * rs)  -- stem meets ball
  local phi0 = math.asin((zj - zc) / rb)
  local p = { { 0, 0 } }
  line_to(p, rs, 0)
  line_to(p, rs, zj)
  arc_to(p, rb, rb, zc, phi0, 0, 12)  -- the equator is a ring: full width
  arc_to(p, rb, rb, zc, 0, pi / 2, 16)
  p[#p] = { 0, zc + rb }
  return p
end

local function knob_volume(rb, rs, ls)
  local zj = ls + rb - math.sqrt(rb * rb - rs * rs)
  local h = rb - math.sqrt(rb * rb - rs * rs)  -- the ball's cap below the stem's end
  return pi * rs * rs * zj + 4 / 3 * pi * rb ^ 3 - pi * h * h * (3 * rb - h) / 3
end

-- mug: solid body cylinder (radius rb, height hb) plus a torus handle in the xz plane, its
-- centre `off` outside the wall (so no handle vertex falls on a body vertex), crossing the wall
local function mug(rb, hb, major, minor, off)
  local body = M.cylinder(rb, hb)
  local handle = M.torus(major, minor)
  M.map(handle, function(x, y, z) return x + rb + off, -z, y + hb / 2 end)  -- rotate about x, move
  return M.concat(body, handle)
end

local function rounded_box_volume(sx, sy, sz, r)
  local a, b, c = sx - 2 * r, sy - 2 * r, sz - 2 * r
  return a * b * c + 2 * r * (a * b + b * c + c * a) + pi * r * r * (a + b + c) + 4 / 3 * pi * r ^ 3
end

-- ------------------------------------------------------------------ the objects

local function cyl(d, h) return function() return M.centre(M.cylinder(d / 2 * MM, h * MM)) end end
local function cyl_volume(d, h) return pi * (d / 2 * MM) ^ 2 * h * MM end
local function ball(d) return function() return M.sphere(d / 2 * MM) end end
local function ball_volume(d) return 4 / 3 * pi * (d / 2 * MM) ^ 3 end
local function box(x, y, z, r)
  return function() return M.box(x * MM, y * MM, z * MM, (r or 0) * MM) end
end

local objects = {
  -- cylinders -----------------------------------------------------------------------------
  {
    name = "pen_10mm", kind_of_object = "cylinder", make = cyl(10, 140),
    extent_mm = { 10, 10, 140 }, volume_m3 = cyl_volume(10, 140),
    labels = { "tripod", "thumb_index", "thumb_2_finger", "light_tool", "lateral_pinch" },
    reason = "A 10 mm pen is far below the wrap sizes of Cutkosky 1989, so it is taken in the "
      .. "small-object precision grasps (tripod for writing, thumb-index or thumb-2 finger to "
      .. "pick it up), the light tool grasp when pressed like a thin tool, or a lateral pinch.",
  },
  {
    name = "marker_20mm", kind_of_object = "cylinder", make = cyl(20, 130),
    extent_mm = { 20, 20, 130 }, volume_m3 = cyl_volume(20, 130),
    labels = { "light_tool", "small_diameter", "adducted_thumb", "tripod", "thumb_index",
      "thumb_2_finger", "thumb_3_finger" },
    reason = "A 20 mm marker or screwdriver handle is Cutkosky's (1989) light tool size; "
      .. "turning a screwdriver needs a power wrap (small diameter, adducted thumb) while "
      .. "writing or picking it up uses the tripod and thumb-finger precision pinches.",
  },
  {
    name = "handle_32mm", kind_of_object = "cylinder", make = cyl(32, 150),
    extent_mm = { 32, 32, 150 }, volume_m3 = cyl_volume(32, 150),
    labels = { "small_diameter", "adducted_thumb", "medium_wrap", "light_tool", "thumb_index",
      "thumb_2_finger", "thumb_3_finger", "thumb_4_finger" },
    reason = "A 32 mm bar is the small diameter heavy wrap and adducted thumb size of "
      .. "Cutkosky 1989, held in the medium wrap or light tool grasp for less forceful work; "
      .. "lifted lightly it is pinched across its diameter with the thumb and one to four fingers.",
  },
  {
    name = "can_50mm", kind_of_object = "cylinder", make = cyl(50, 100),
    extent_mm = { 50, 50, 100 }, volume_m3 = cyl_volume(50, 100),
    labels = { "medium_wrap", "large_diameter", "small_diameter", "thumb_4_finger",
      "thumb_3_finger", "thumb_2_finger", "precision_disk" },
    reason = "A 50 mm can lies between Cutkosky's (1989) small and large heavy wraps and matches "
      .. "the medium wrap; for a light, careful pick it is pinched across (thumb-4/3/2 finger) or "
      .. "taken from the top rim with a precision disk grasp.",
  },
  {
    name = "bottle_70mm", kind_of_object = "bottle",
    make = function() return M.centre(M.lathe(bottle_profile(35 * MM, 130 * MM, 12.5 * MM, 165 * MM, 200 * MM))) end,
    extent_mm = { 70, 70, 200 }, volume_m3 = bottle_volume(35 * MM, 130 * MM, 12.5 * MM, 165 * MM, 200 * MM),
    labels = { "large_diameter", "medium_wrap", "thumb_4_finger", "small_diameter",
      "thumb_index", "thumb_2_finger", "tripod" },
    reason = "The 70 mm body is a large diameter (bottle or can) wrap or medium wrap in Cutkosky "
      .. "1989, or a thumb-4 finger pinch; the 25 mm neck is wrapped (small diameter) to carry or "
      .. "pour, pinched with thumb and one or two fingers, and its cap turned with a tripod.",
  },
  {
    name = "jar_90mm", kind_of_object = "cylinder", make = cyl(90, 120), holdout = true,
    extent_mm = { 90, 90, 120 }, volume_m3 = cyl_volume(90, 120),
    labels = { "large_diameter", "power_disk", "precision_disk", "thumb_4_finger" },
    reason = "A 90 mm jar is Cutkosky's (1989) large diameter heavy wrap size, too large for the "
      .. "medium wrap; from the top its lid is a power disk (opening it) or precision disk, and "
      .. "a light lift spans it with the thumb against four fingers.",
  },
  -- balls ---------------------------------------------------------------------------------
  {
    name = "walnut_30mm", kind_of_object = "sphere", make = ball(30),
    extent_mm = { 30, 30, 30 }, volume_m3 = ball_volume(30),
    labels = { "tripod", "thumb_index", "thumb_2_finger", "thumb_3_finger", "precision_sphere" },
    reason = "A 30 mm ball is the tripod size of Cutkosky 1989 (small ball or pen cap); being "
      .. "small it is held in precision grasps: the thumb-finger pinches or at the fingertips "
      .. "all round (precision sphere).",
  },
  {
    name = "golf_ball_45mm", kind_of_object = "sphere", make = ball(45), holdout = true,
    extent_mm = { 45, 45, 45 }, volume_m3 = ball_volume(45),
    labels = { "power_sphere", "precision_sphere", "tripod", "thumb_3_finger", "thumb_2_finger",
      "thumb_index" },
    reason = "A 45 mm ball sits between Cutkosky's (1989) tripod and sphere sizes: it is held "
      .. "at the fingertips (precision sphere, tripod, thumb-finger pinches) for placing it, or "
      .. "enclosed in the palm (power sphere) for throwing or carrying.",
  },
  {
    name = "ball_70mm", kind_of_object = "sphere", make = ball(70),
    extent_mm = { 70, 70, 70 }, volume_m3 = ball_volume(70),
    labels = { "power_sphere", "precision_sphere", "thumb_4_finger", "thumb_3_finger" },
    reason = "A 70 mm tennis ball or orange is Cutkosky's (1989) power sphere size in the palm "
      .. "and near the precision sphere size at the fingertips; picked up lightly it is pinched "
      .. "by the thumb against three or four fingers.",
  },
  {
    name = "egg_45x60mm", kind_of_object = "ellipsoid", holdout = true,
    make = function() return M.ellipsoid(22.5 * MM, 30 * MM) end,
    extent_mm = { 45, 45, 60 }, volume_m3 = 4 / 3 * pi * (22.5 * MM) ^ 2 * 30 * MM,
    labels = { "precision_sphere", "tripod", "thumb_3_finger", "thumb_2_finger", "thumb_index",
      "power_sphere" },
    reason = "A fragile 45 x 60 mm egg calls for the sensitive precision grasps of Cutkosky 1989 "
      .. "(precision sphere, tripod, thumb-finger pinches); it can also be cupped gently in the "
      .. "palm like a small power sphere.",
  },
  -- disks ---------------------------------------------------------------------------------
  {
    name = "jar_lid_70mm", kind_of_object = "disk", make = cyl(70, 15),
    extent_mm = { 70, 70, 15 }, volume_m3 = cyl_volume(70, 15),
    labels = { "precision_disk", "power_disk", "thumb_4_finger", "thumb_3_finger" },
    reason = "A 70 mm jar lid is the precision disk example of Cutkosky 1989; a tight lid is "
      .. "turned with the palm on its face (power disk), and a loose one is picked up by its rim "
      .. "with the thumb against three or four fingers.",
  },
  {
    name = "disk_100mm", kind_of_object = "disk", make = cyl(100, 20),
    extent_mm = { 100, 100, 20 }, volume_m3 = cyl_volume(100, 20),
    labels = { "power_disk", "precision_disk", "thumb_4_finger", "platform" },
    reason = "A 100 mm disk is the power disk size of Cutkosky 1989 (palm on the face); it can "
      .. "also be spanned at the fingertips (precision disk), pinched at its rim by the thumb "
      .. "and four fingers, or carried flat on the hand (platform).",
  },
  -- thin plates ---------------------------------------------------------------------------
  {
    name = "credit_card", kind_of_object = "plate", make = box(85.6, 54, 0.8),
    extent_mm = { 85.6, 54, 0.8 }, volume_m3 = 85.6 * 54 * 0.8 * MM ^ 3,
    labels = { "lateral_pinch", "thumb_index", "thumb_2_finger" },
    reason = "A 0.8 mm ID-1 card is the thin flat object of Cutkosky's (1989) lateral pinch "
      .. "(key or card against the side of the index) and is otherwise pinched between the "
      .. "thumb and the index or two fingers.",
  },
  {
    name = "key_50x22mm", kind_of_object = "plate", make = box(50, 22, 2), holdout = true,
    extent_mm = { 50, 22, 2 }, volume_m3 = 50 * 22 * 2 * MM ^ 3,
    labels = { "lateral_pinch", "thumb_index", "thumb_2_finger" },
    reason = "Turning a key is Cutkosky's (1989) lateral pinch example; a 2 mm plate can also "
      .. "be picked up with a thumb-index or thumb-2 finger pinch.",
  },
  -- boxes ---------------------------------------------------------------------------------
  {
    name = "juice_box", kind_of_object = "box", make = box(70, 40, 150),
    extent_mm = { 70, 40, 150 }, volume_m3 = 70 * 40 * 150 * MM ^ 3,
    labels = { "medium_wrap", "large_diameter", "thumb_4_finger", "thumb_3_finger",
      "thumb_2_finger" },
    reason = "A 70 x 40 mm prism is wrapped like Cutkosky's (1989) medium or large diameter "
      .. "prismatic grasps to drink from, and pinched across its 40 mm side with the thumb and "
      .. "two to four fingers to pick it up.",
  },
  {
    name = "cube_60mm", kind_of_object = "box", make = box(60, 60, 60), holdout = true,
    extent_mm = { 60, 60, 60 }, volume_m3 = (60 * MM) ^ 3,
    labels = { "thumb_4_finger", "thumb_3_finger", "medium_wrap", "power_sphere",
      "precision_sphere" },
    reason = "A 60 mm cube is pinched across its faces with the thumb against three or four "
      .. "fingers (Cutkosky 1989 prismatic precision) or wrapped; being compact it is also held "
      .. "like the 60-70 mm spheres, in the palm or at the fingertips from above.",
  },
  {
    name = "bar_25mm", kind_of_object = "box", make = box(25, 25, 100), holdout = true,
    extent_mm = { 25, 25, 100 }, volume_m3 = 25 * 25 * 100 * MM ^ 3,
    labels = { "small_diameter", "adducted_thumb", "light_tool", "thumb_index", "thumb_2_finger",
      "thumb_3_finger" },
    reason = "A 25 mm square bar is a prismatic handle between Cutkosky's (1989) light tool and "
      .. "small diameter sizes, wrapped for force; its 25 mm width is the thumb-index pinch "
      .. "size for a light pick-up.",
  },
  {
    name = "handle_block_30mm", kind_of_object = "rounded box", make = box(30, 30, 120, 5),
    extent_mm = { 30, 30, 120 }, volume_m3 = rounded_box_volume(30 * MM, 30 * MM, 120 * MM, 5 * MM),
    labels = { "small_diameter", "adducted_thumb", "medium_wrap", "light_tool", "thumb_2_finger",
      "thumb_3_finger", "thumb_4_finger" },
    reason = "A 30 mm handle with rounded edges is Cutkosky's (1989) small diameter and adducted "
      .. "thumb wrap size (32 mm), or a medium wrap or light tool grasp for lighter use; it is "
      .. "pinched across with the thumb and fingers to pick it up.",
  },
  -- ring, knob, mug -----------------------------------------------------------------------
  {
    name = "ring_60mm", kind_of_object = "torus",
    make = function() return M.torus(25 * MM, 5 * MM) end,
    extent_mm = { 60, 60, 10 }, volume_m3 = 2 * pi * pi * 25 * MM * (5 * MM) ^ 2,
    labels = { "thumb_index", "thumb_2_finger", "precision_disk", "thumb_3_finger", "thumb_4_finger",
      "platform" },
    reason = "Its 10 mm tube is pinched with the thumb and one or two fingers (Cutkosky 1989 "
      .. "precision); the 60 mm ring is taken from above by its rim like the 70 mm jar lid, at "
      .. "the fingertips (precision disk) or with the thumb against three or four fingers; or "
      .. "carried with a finger hooked through it (the non-prehensile hook).",
  },
  {
    name = "drawer_knob", kind_of_object = "knob", holdout = true,
    make = function() return M.centre(M.lathe(knob_profile(15 * MM, 6 * MM, 20 * MM))) end,
    extent_mm = { 30, 30, 50 }, volume_m3 = knob_volume(15 * MM, 6 * MM, 20 * MM),
    labels = { "tripod", "thumb_index", "thumb_2_finger", "thumb_3_finger", "precision_sphere" },
    reason = "A 30 mm knob is the tripod size of Cutkosky 1989 (small ball); pulling a drawer "
      .. "needs little force, so it is held in precision grasps: the tripod, thumb-finger "
      .. "pinches or the fingertips round the ball.",
  },
  {
    name = "mug_80mm", kind_of_object = "mug",
    make = function() return M.centre(mug(40 * MM, 95 * MM, 27 * MM, 5.5 * MM, 2 * MM)) end,
    extent_mm = { 114.5, 80, 95 },
    volume_m3 = cyl_volume(80, 95) + 2 * pi * pi * 27 * MM * (5.5 * MM) ^ 2,  -- sum of the shells
    labels = { "large_diameter", "platform", "lateral_pinch", "thumb_index", "thumb_4_finger",
      "precision_disk" },
    reason = "The 80 mm body is Cutkosky's (1989) large diameter wrap example; the 11 mm handle "
      .. "is hooked with the fingers (non-prehensile hook) or pinched between the thumb and the "
      .. "index (lateral or thumb-index), and the body is lifted at the fingertips from the "
      .. "side or the rim.",
  },
}

for _, o in ipairs(objects) do o.holdout = o.holdout or false end

-- the objects in a fixed order (a new array; the entries are shared)
function M.list()
  local out = {}
  for i, o in ipairs(objects) do out[i] = o end
  return out
end

-- the entry called `name`, or nil
function M.get(name)
  for _, o in ipairs(objects) do if o.name == name then return o end end
  return nil
end

-- ------------------------------------------------------------------ OBJ output

local function num(x)
  if math.abs(x) < 1e-15 then x = 0 end  -- cos(pi/2) and friends: no -0 or 1e-18 in the file
  return string.format("%.9g", x)
end

-- OBJ text of a mesh: a header comment, v lines, f lines (1-based)
function M.obj_text(mesh, title)
  local lines = { "# " .. (title or "object") .. ", units: m, made by bench/validity_objects.lua",
    ("# %d vertices, %d triangles"):format(#mesh.vertices, #mesh.triangles) }
  for _, v in ipairs(mesh.vertices) do
    lines[#lines + 1] = "v " .. num(v[1]) .. " " .. num(v[2]) .. " " .. num(v[3])
  end
  for _, t in ipairs(mesh.triangles) do lines[#lines + 1] = ("f %d %d %d"):format(t[1], t[2], t[3]) end
  lines[#lines + 1] = ""
  return table.concat(lines, "\n")
end

-- writes the entry's OBJ file; `mesh` (optional) is the entry's make() result if already made.
-- true, or nil and a message
function M.write(entry, path, mesh)
  local text = M.obj_text(mesh or entry.make(), entry.name .. " (" .. entry.kind_of_object .. ")")
  if graspsim and graspsim.write_file_atomic then return graspsim.write_file_atomic(path, text) end
  local f, err = io.open(path, "w")
  if not f then return nil, err end
  local ok, werr = f:write(text)
  f:close()
  if not ok then return nil, werr end
  return true
end

return M
