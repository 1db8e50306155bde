-- Thesis Fig. 5.2: a precision grasp of a small sphere with the thumb, index and middle
-- fingertips, by finger posture prediction (Ch. 5), on a standing upper body whose wrist pose
-- comes from upper-body posture prediction. Renders the starting (neutral) and final postures.
-- Run: graspsim run worlds/precision_sphere.lua [--out DIR]
-- Asserts: the wrist pose is reached; the three fingertips reach their targets on the sphere
-- within 1 mm (thesis form); with collision avoidance no sensor sphere is inside the ball; the
-- PNGs are written.
local args = require "graspsim.args"
local opt = args.parse({...}, { out = "string" })
local out = opt.out or "out/worlds/precision_sphere"
assert(graspsim.mkdir_p(out))

local function add(a, b, s) return { a[1] + s * b[1], a[2] + s * b[2], a[3] + s * b[3] } end
local function sub(a, b) return { a[1] - b[1], a[2] - b[2], a[3] - b[3] } end
local function norm(a) return math.sqrt(a[1] ^ 2 + a[2] ^ 2 + a[3] ^ 2) end
local function unit(a) local n = norm(a); return { a[1] / n, a[2] / n, a[3] / n } end

-- the body stands on the floor (pelvis frame at hip height 0.530 S)
local stature = 1.75
local body = assert(graspsim.posture.body{ stature = stature })
local pelvis = { { 1, 0, 0, 0 }, { 0, 1, 0, 0 }, { 0, 0, 1, 0.530 * stature }, { 0, 0, 0, 1 } }
-- the right wrist in front of the chest, palm down and slightly inwards, fingers forward
local ub = graspsim.posture.upper_body(body, {
  side = "right", p = { 0.33, -0.14, 0.530 * stature + 0.20 },
  palm_normal = { 0, 0.2, -1 }, finger_dir = { 1, 0.2, -0.1 },
}, { pelvis_pose = pelvis })
assert(ub.status == "solved", "upper body: " .. ub.status)
print(string.format("upper body: %s in %.1f ms, comfort score %.2f, comfortable %s",
  ub.status, 1e3 * ub.seconds, ub.comfort.score, tostring(ub.comfort.comfortable)))
local X_WH = body:hand_pose(ub.q, "right", pelvis)

-- the ball: 20 mm radius, centred between the neutral thumb tip and the index and middle tips
-- (weights 0.6, 0.2, 0.2) and 8 mm further palmar; the targets are the points of its surface facing those tips
local hand = assert(graspsim.hand.load{ side = "right", preset = "male50" })
local neutral = hand:posture("neutral")
local tips = hand:fk(neutral, X_WH).fingertips
local palm_down = { -X_WH[1][3], -X_WH[2][3], -X_WH[3][3] }
local c = { 0, 0, 0 }
for f, w in pairs { thumb = 0.6, index = 0.2, middle = 0.2 } do c = add(c, tips[f], w) end
c = add(c, palm_down, 0.008)
local r = 0.020
local targets = {}
for _, f in ipairs { "thumb", "index", "middle" } do
  targets[f] = add(c, unit(sub(tips[f], c)), r)
end
local ball = graspsim.mesh.sphere{ radius = r, subdivisions = 4 }
local ball_pose = { { 1, 0, 0, c[1] }, { 0, 1, 0, c[2] }, { 0, 0, 1, c[3] }, { 0, 0, 0, 1 } }

-- thesis form (Eq. 5.1-5.3): the three fingertips on their targets
local res = graspsim.posture.fingers(hand, targets, { pose = X_WH })
assert(res.status == "solved", "fingers: " .. res.status)
for _, t in ipairs(res.tips) do
  assert(t.residual < 1e-3, t.finger .. " misses its target by " .. t.residual .. " m")
  print(string.format("  %-6s residual %.2e m", t.finger, t.residual))
end
print(string.format("fingers: %s in %.1f ms (%d iterations)", res.status, 1e3 * res.seconds, res.iterations))
-- with collision avoidance the sensor spheres stay outside the ball: here the middle finger
-- cannot put its pad on its target without a sensor entering the ball, so the result is the
-- minimal violation (reported, not asserted to reach)
local safe = graspsim.posture.fingers(hand, targets, { pose = X_WH, object = ball, object_pose = ball_pose })
assert(safe.min_clearance > -1e-4, "a sensor sphere is inside the ball by " .. -safe.min_clearance .. " m")
local worst = 0
for _, t in ipairs(safe.tips) do worst = math.max(worst, t.residual) end
print(string.format("with collision avoidance: %s, worst residual %.1f mm, min sensor clearance %.2f mm",
  safe.status, 1e3 * worst, 1e3 * safe.min_clearance))

-- the world: the hand (a Bullet multibody) on the wrist, the ball a static body
local world = graspsim.world.new{}
local id = world:add_hand(hand, { pose = X_WH })
world:add_object(ball, { pose = ball_pose, color = { 0.55, 0.75, 0.95 } })
local markers = {}
for _, p in pairs(targets) do markers[#markers + 1] = { p = p, radius = 0.0035, color = { 0.9, 0.1, 0.1 } } end
local view = { -0.35, 1.0, 0.55 }
local files = {}
world:set_posture(id, neutral)
files[1] = graspsim.path_join(out, "precision_sphere_start.png")
assert(graspsim.posture.render(files[1], { world = world, markers = markers, view = view, width = 640, height = 480 }))
world:set_posture(id, res.q)
world:step(1)
files[2] = graspsim.path_join(out, "precision_sphere.png")
assert(graspsim.posture.render(files[2], { world = world, markers = markers, view = view, width = 640, height = 480 }))
world:set_posture(id, safe.q)
files[4] = graspsim.path_join(out, "precision_sphere_collision.png")
assert(graspsim.posture.render(files[4], { world = world, markers = markers, view = view, width = 640, height = 480 }))
world:set_posture(id, res.q)
files[3] = graspsim.path_join(out, "precision_sphere_body.png")
assert(graspsim.posture.render(files[3], { world = world, body = body, body_q = ub.q, pelvis_pose = pelvis,
  markers = markers, view = { -1, 0.7, -0.3 }, width = 480, height = 640 }))
for _, png in ipairs(files) do
  local f = assert(io.open(png, "rb"))
  assert(f:read(8) == "\137PNG\r\n\26\n", "a PNG was written")
  f:close()
end
print("precision_sphere: ok, " .. files[2])
