-- summary: render every hand shape of the grasp database to one contact sheet and list them
--
-- graspsim grasps [--out DIR] [--db FILE] [--side right|left] [--preset NAME] [--size PX]
-- Writes DIR/grasp_database.png (two views per grasp: palm side and thumb side, the contact
-- samples drawn) and prints each grasp with its kind, contact samples and feature count.
-- The committed docs/images/grasp_database.png is made with --out docs/images.
local args = require "graspsim.args"
local usage = "graspsim grasps [--out DIR] [--db FILE] [--side right|left] [--preset NAME] [--size PX]"
local opt, rest = args.parse({...}, { out = "string", db = "string", side = "string", preset = "string",
  size = "integer" }, usage)
if #rest > 0 then graspsim.usage_error("unexpected argument '" .. rest[1] .. "'\nusage: " .. usage) end

local out = opt.out or "out/grasps"
local hand, err = graspsim.hand.load{ side = opt.side or "right", preset = opt.preset }
if not hand then graspsim.usage_error(err) end
local db, derr = graspsim.grasp.load_database(hand, { path = opt.db })
if not db then graspsim.usage_error(derr) end
assert(graspsim.mkdir_p(out))
local px = opt.size or 300
local s = hand:info().side == "left" and -1 or 1
local views = {
  { view = { -0.35, -0.45 * s, 1 }, up = { 1, 0, 0 } },   -- palm side
  { view = { -0.15, -1 * s, 0.35 }, up = { 1, 0, 0 } },    -- thumb side
}
local world = graspsim.world.new{ gravity = { 0, 0, 0 } }
local id = world:add_hand(hand)
local tiles, labels, tmp = {}, {}, {}
print(("%-3s %-18s %-15s %-34s %5s  %s"):format("#", "name", "kind", "label", "feat", "contacts"))
for i, name in ipairs(db:names()) do
  local g = db:grasp(name)
  world:set_posture(id, g.q)
  for k, v in ipairs(views) do
    local path = graspsim.path_join(out, ("grasp_%02d_%d.png"):format(i, k))
    assert(world:render(path, { width = px, height = px, view = v.view, up = v.up, samples = true }))
    tiles[#tiles + 1] = path
    tmp[#tmp + 1] = path
    labels[#labels + 1] = k == 1 and (g.cutkosky > 0 and ("%d %s"):format(g.cutkosky, g.label) or g.label) or "(thumb side)"
  end
  print(("%-3d %-18s %-15s %-34s %5d  %s"):format(i, name, g.kind, g.label, g.features, table.concat(g.contacts, " ")))
end
local sheet = graspsim.path_join(out, "grasp_database.png")
assert(graspsim.image.contact_sheet(sheet, tiles, labels, 8))
for _, t in ipairs(tmp) do os.remove(t) end
print(("database: %s (%d grasps)"):format(db:path(), #db))
print(("contact sheet: %s"):format(sheet))
