// tests of lua/src/lua_quality.cpp (the Lua bindings)
#include "lua_test_util.h"

namespace gs::lua {
namespace {

TEST(LuaQuality, ContactsFromAPosedHandOnARealMesh) {
  // the YCB tennis ball pressed into the palm: the contacts come from the world (manifolds and
  // sensors), the quality is computed about the ball's centre of mass; palm contacts alone
  // cannot resist every wrench, so no force closure, but the computation succeeds
  lua_test_ok(std::string("local dir = '") + GRASPSIM_SHARED_MESHES_DIR + "'\n" + R"(
    local ball = assert(graspsim.mesh.load(dir .. "/ycb_056_tennis_ball.obj"))
    local info = ball:info()
    local r = info.max_extent / 2
    local hand = graspsim.hand.load{}
    local w = graspsim.world.new{ gravity = { 0, 0, 0 } }
    local id = w:add_hand(hand)
    w:set_posture(id, hand:posture("flat"))
    local c = info.centroid
    local palm_z = -0.19 * hand:info().breadth
    local obj = w:add_object(ball, { pose = {
      { 1, 0, 0, 0.05 - c[1] }, { 0, 1, 0, -c[2] }, { 0, 0, 1, palm_z - r + 0.002 - c[3] }, { 0, 0, 0, 1 } } })
    local contacts = graspsim.quality.world_contacts(w, id, obj)
    assert(#contacts >= 1, "the palm touches the ball")
    local palm = false
    for _, k in ipairs(contacts) do
      palm = palm or k.link == 0
      -- normals point into the ball, which lies under the palm (the palm faces -z)
      assert(k.n[3] < -0.5, k.link_name .. " normal " .. k.n[3])
    end
    assert(palm, "a palm contact")
    local q = graspsim.quality.grasp(contacts, { mu = 0.5 })
    assert(q.status ~= "failed", q.message)
    assert(not q.force_closure and q.epsilon == 0)
    -- six contacts around the ball's equator and poles are force closure
    local six = {}
    for _, d in ipairs({ {1,0,0}, {-1,0,0}, {0,1,0}, {0,-1,0}, {0,0,1}, {0,0,-1} }) do
      six[#six + 1] = { p = { c[1] + r * d[1], c[2] + r * d[2], c[3] + r * d[3] }, n = { -d[1], -d[2], -d[3] } }
    end
    local q6 = graspsim.quality.grasp(six, { mu = 0.5, object = ball })
    assert(q6.status == "ok" and q6.force_closure and q6.epsilon > 0, q6.status)
    assert(#q6.weakest_direction == 6)
  )");
  lua_test_error("graspsim.quality.grasp({ { p = {0,0,0} } })", "contact 1 field 'n'");
  lua_test_error("graspsim.quality.grasp({}, { mu = 'high' })", "mu");
}

}  // namespace
}  // namespace gs::lua
