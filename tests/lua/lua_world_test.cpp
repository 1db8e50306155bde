// tests of lua/src/lua_world.cpp (the Lua bindings)
#include "lua_test_util.h"

#include <cstdlib>

namespace gs::lua {
namespace {

TEST(LuaWorld, BuildsStepsAndRendersAHandWithAnObject) {
  const char* out = std::getenv("GRASPSIM_TEST_OUT");
  const std::string png = std::string(out ? out : "/tmp") + "/lua_world/hand.png";
  lua_test_ok("local png = '" + png + "'\n" + R"(
    local hand = graspsim.hand.load{}
    local w = graspsim.world.new{ time_step = 1 / 240 }
    local id = w:add_hand(hand, { pose = { {1,0,0,0}, {0,1,0,0}, {0,0,1,0.5}, {0,0,0,1} } })
    assert(id == 1)
    w:set_posture(id, hand:posture("fist"))
    local q = w:posture(id)
    assert(math.abs(q[7] - hand:posture("fist")[7]) < 1e-12)
    local ball = graspsim.mesh.sphere{ radius = 0.03 }
    local b = w:add_object(ball, { dynamic = true, mass = 0.1,
      pose = { {1,0,0,0.3}, {0,1,0,0}, {0,0,1,1}, {0,0,0,1} } })
    local t = w:step(120)
    assert(math.abs(t - 0.5) < 1e-9)
    local z = w:object_pose(b)[3][4]
    assert(z < 1 - 1.0 and z > 1 - 1.4, z)  -- free fall of 0.5 s: 1.23 m
    assert(w:hand_pose(id)[3][4] == 0.5, "the wrist is held")
    local palm = w:link_pose(id, 0)
    assert(palm[3][4] == 0.5)
    assert(w:render(png, { width = 160, height = 120, sensors = true }))
    local ok, err = w:render("/proc/nope/x.png", { width = 16, height = 16 })
    assert(ok == nil and err:find("/proc/nope/x.png"), err)
  )");
  std::string report;
  EXPECT_NE(lua_test_run(R"(
    local w = graspsim.world.new{}
    local h = graspsim.hand.load{}
    local id = w:add_hand(h)
    local q = h:posture("neutral"); q[1] = 0/0
    w:set_posture(id, q)
  )", &report), kExitOk);
  EXPECT_NE(report.find("Q1"), std::string::npos) << report;
  EXPECT_NE(report.find("binding_test.lua:6"), std::string::npos) << report;
  lua_test_error("graspsim.world.new{ time_step = 0 }", "time_step");
  lua_test_error("local w = graspsim.world.new{}; w:set_posture(3, {})", "hand id");
  // the hold test's speed options reach C++ and are validated there; a render's near plane too
  lua_test_error(R"(
    local h = graspsim.hand.load{}
    graspsim.physics.hold(h, graspsim.mesh.sphere{ radius = 0.03 }, h:posture("neutral"), { threads = 0 })
  )", "threads");
  lua_test_error(R"(
    local h = graspsim.hand.load{}
    graspsim.physics.hold(h, graspsim.mesh.sphere{ radius = 0.03 }, h:posture("neutral"), { friction_warm_start = 2 })
  )", "friction_warm_start");
  // compact_solver = false (bullet's own iterations, for comparison) is taken and gives the
  // default's numbers
  lua_test_ok(R"(
    local h = graspsim.hand.load{}
    local m = graspsim.mesh.sphere{ radius = 0.03 }
    local o = { force_ramps = false, torque_ramps = false, weakest_direction = false, gravity_time = 0.1, settle_time = 0.1 }
    local a = graspsim.physics.hold(h, m, h:posture("neutral"), o)
    o.compact_solver = false
    local b = graspsim.physics.hold(h, m, h:posture("neutral"), o)
    assert(a.settle_translation == b.settle_translation and a.gravity_held == b.gravity_held)
    for i, r in ipairs(a.results) do assert(r.translation == b.results[i].translation, r.name) end
  )");
  lua_test_error(R"(
    local h = graspsim.hand.load{}
    graspsim.physics.hold(h, graspsim.mesh.sphere{ radius = 0.03 }, h:posture("neutral"), { compact_solvr = false })
  )", "compact_solvr");
  lua_test_ok(R"(
    local w = graspsim.world.new{}
    w:add_hand(graspsim.hand.load{})
    local ok, msg = w:render(os.tmpname() .. ".png", { eye = {0, -1, 0}, target = {0, 0, 0}, near = -1 })
    assert(ok == nil and msg:find("near_m must be finite and >= 0, got %-1"), tostring(msg))
  )");
}

}  // namespace
}  // namespace gs::lua
