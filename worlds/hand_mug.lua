-- A right hand (50th percentile male) wrapped around the YCB mug in a Bullet world: the hand
-- held at the wrist, the mug a static body; one second of simulation, then a render.
-- Run: graspsim run worlds/hand_mug.lua [--out DIR]
-- Asserts: the world builds and steps without NaN, the wrist stays held, the PNG is written.
local args = require "graspsim.args"
local opt = args.parse({...}, { out = "string", meshes = "string" })
local out = opt.out or "out/worlds/hand_mug"
local meshes = opt.meshes or os.getenv("GRASPSIM_MESHES") or
  graspsim.path_join(graspsim.data_dir, "..", "shared", "meshes")

local mug, warnings = graspsim.mesh.load(graspsim.path_join(meshes, "ycb_025_mug.obj"))
assert(mug, warnings)
local info = mug:info()
assert(info.closed, "the YCB mug scan is closed")

local hand = assert(graspsim.hand.load{ side = "right", preset = "male50" })
local world = graspsim.world.new{}
-- the mug stands on z = 0; the hand reaches over it from above, palm down (hand frame
-- aligned with the world: x distal, y radial, z dorsal = up), palm centre over the opening
local c = info.centroid
local top = info.bbox_max[3]
local pose = {
  { 1, 0, 0, c[1] - 0.045 },
  { 0, 1, 0, c[2] },
  { 0, 0, 1, top + 0.03 },
  { 0, 0, 0, 1 },
}
local id = world:add_hand(hand, { pose = pose })
world:add_object(mug, { color = { 0.85, 0.85, 0.9 } })
local q = hand:set(hand:posture("neutral"), {
  Q7 = math.rad(45), Q8 = math.rad(40), Q11 = math.rad(45), Q12 = math.rad(40),
  Q17 = math.rad(45), Q18 = math.rad(40), Q23 = math.rad(45), Q24 = math.rad(40),
})
world:set_posture(id, q)
local t = world:step(240)
assert(math.abs(t - 1.0) < 1e-9, "one second simulated")
for _, v in ipairs(world:posture(id)) do assert(v == v, "joint angle is NaN after stepping") end
local held = world:hand_pose(id)
assert(math.abs(held[1][4] - pose[1][4]) < 1e-9, "the wrist is held")

assert(graspsim.mkdir_p(out))
local png = graspsim.path_join(out, "hand_mug.png")
assert(world:render(png, { width = 640, height = 480, view = { 0.4, 1, -0.35 }, sensors = true }))
local f = assert(io.open(png, "rb"))
assert(f:read(8) == "\137PNG\r\n\26\n", "a PNG was written")
f:close()
print("hand_mug: ok, " .. png)
