// graspsim.grasp from Lua: the stages a pipeline chains (object, match, align, cluster).
#include "lua_test_util.h"

namespace gs::lua {
namespace {

TEST(LuaGrasp, RankAlignAndClusterOnASphere) {
  lua_test_ok(R"(
    local hand = graspsim.hand.load{}
    local db = assert(graspsim.grasp.load_database(hand))
    local ball = graspsim.mesh.sphere{ radius = 0.04 }
    assert(ball, "graspsim.mesh.sphere")
    local obj = graspsim.grasp.object(ball, { count = 400, seed = 3 })
    assert(#obj:samples() == 400)
    local ranking = graspsim.grasp.match(db, obj)
    assert(#ranking >= 16, "every grasp is ranked")
    for i = 2, #ranking do assert(ranking[i - 1].score <= ranking[i].score, "best first") end
    local top = {}
    for i = 1, 3 do top[ranking[i].name] = true end
    assert(top.power_sphere or top.precision_sphere or top.tripod, "a spherical grasp near the top")
    local r = graspsim.grasp.align(db, obj, "power_sphere", { distance_threshold = 0.010, max_alignments = 60 })
    assert(#r.alignments > 0, "the power sphere aligns on a 40 mm ball")
    local a = r.alignments[1]
    assert(#a.position == 3 and #a.palm_normal == 3 and #a.finger_direction == 3)
    assert(a.rms_error <= 0.010)
    local c = graspsim.grasp.cluster(r.alignments, { k = 2, seed = 1 })
    assert(c.k >= 1 and #c.groups == c.k)
    local members = 0
    for _, g in ipairs(c.groups) do members = members + g.size end
    assert(members + #c.outliers == #r.alignments, "every pose is in a group or an outlier")
    -- same seed, same result
    local c2 = graspsim.grasp.cluster(r.alignments, { k = 2, seed = 1 })
    assert(c2.groups[1].medoid == c.groups[1].medoid)
    -- the options of the C++ API: one pose per object sample still finds poses, and the
    -- exact-only baseline (no distance grid) finds as many as the grid
    local capped = graspsim.grasp.align(db, obj, "power_sphere", { distance_threshold = 0.010, max_alignments = 60,
      max_per_anchor = 1 })
    assert(#capped.alignments > 0, "max_per_anchor = 1")
    local exact = graspsim.grasp.align(db, obj, "power_sphere", { distance_threshold = 0.010, max_alignments = 60,
      use_distance_grid = false })
    assert(#exact.alignments == #r.alignments, ("grid %d, exact %d"):format(#r.alignments, #exact.alignments))
  )");
}

TEST(LuaGrasp, BadInputIsAnError) {
  // each call after the same preamble: the error names the bad input
  const std::string preamble = R"(
    local hand = graspsim.hand.load{}
    local db = assert(graspsim.grasp.load_database(hand))
    local obj = graspsim.grasp.object(graspsim.mesh.sphere{ radius = 0.04 }, { count = 100 })
  )";
  for (const auto& [call, needle] : std::vector<std::pair<std::string, std::string>>{
           {R"(graspsim.grasp.align(db, obj, "no_such_grasp"))", "no_such_grasp"},
           {R"(graspsim.grasp.align(db, obj, "power_sphere", { distance_threshold = -1 }))", "distance_threshold"},
           {R"(graspsim.grasp.align(db, obj, "power_sphere", { max_per_anchor = -2 }))", "max_per_anchor"}}) {
    lua_test_error(preamble + call, needle);
  }
}

}  // namespace
}  // namespace gs::lua
