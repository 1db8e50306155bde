// tests of lua/src/lua_hand.cpp (the Lua bindings)
#include "lua_test_util.h"

namespace gs::lua {
namespace {

TEST(LuaHand, PresetsJointsByNameAndIndexAndFk) {
  lua_test_ok(R"(
    local presets = graspsim.hand.presets()
    assert(#presets == 6, #presets)
    local p = graspsim.hand.preset("male95")
    assert(math.abs(p.length - 0.210) < 1e-12)
    local h = assert(graspsim.hand.load{ preset = "female5" })
    local info = h:info()
    assert(info.num_joints == 25 and info.side == "right" and info.num_samples == 26)
    local joints = h:joints()
    assert(joints[8].name == "Q8" and joints[8].label == "index_pip_flexion")
    assert(math.abs(joints[8].upper - math.rad(100)) < 1e-12)
    assert(h:joint_index("Q8") == 8 and h:joint_index("index_pip_flexion") == 8)
    assert(h:joint_index("nope") == nil)
    local q = h:set(h:posture("neutral"), { Q8 = 0.5, [9] = 0.25, middle_pip_flexion = 0.75 })
    assert(q[8] == 0.5 and q[9] == 0.25 and q[12] == 0.75)
    local fk = h:fk(h:posture("flat"))
    assert(#fk.links == 25)
    -- the middle fingertip pad lies about one hand length from the wrist in the flat hand
    assert(math.abs(fk.fingertips.middle[1] - 0.165) < 0.012, fk.fingertips.middle[1])
    local left = assert(graspsim.hand.load{ side = "left" })
    assert(left:joints()[1].name == "Q26")
    local lfk = left:fk(left:posture("flat"))
    assert(lfk.fingertips.thumb[2] < 0, "the left thumb is at -y")
    local custom = assert(graspsim.hand.load{ length = 0.2, breadth = 0.09 })
    assert(custom:info().preset == "custom")
  )");
}

TEST(LuaHand, ExpectedFailuresReturnNilAndMisuseRaises) {
  lua_test_ok(R"(
    local h, err = graspsim.hand.load{ preset = "giant" }
    assert(h == nil and err:find("giant"), err)
    local h2, err2 = graspsim.hand.load{ length = 193 }
    assert(h2 == nil and err2:find("193"), err2)
    local hand = graspsim.hand.load{}
    local q, perr = hand:posture("wave")
    assert(q == nil and perr:find("wave"))
  )");
  lua_test_error("graspsim.hand.load{ sied = 'left' }", "sied");
  lua_test_error("local h = graspsim.hand.load{}; h:set(h:posture('neutral'), { Q99 = 1 })", "Q99");
  lua_test_error("local h = graspsim.hand.load{}; h:set(h:posture('neutral'), { Q8 = 3.0 })", "outside");
  lua_test_error("local h = graspsim.hand.load{}; h:fk({1, 2, 3})", "25");
}

}  // namespace
}  // namespace gs::lua
