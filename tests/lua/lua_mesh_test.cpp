// tests of lua/src/lua_mesh.cpp (the Lua bindings)
#include "lua_test_util.h"

namespace gs::lua {
namespace {

TEST(LuaMesh, LoadsRealMeshesWithWarningsAndPrimitives) {
  lua_test_ok(std::string("local dir = '") + GRASPSIM_SHARED_MESHES_DIR + "'\n" + R"(
    local mug, warnings = graspsim.mesh.load(dir .. "/bullet_mug.obj")
    assert(mug, warnings)
    assert(#warnings >= 1 and warnings[1]:find("open"), warnings[1])
    local info = mug:info()
    assert(not info.closed and info.boundary_edges == 24)
    local teddy, tw = graspsim.mesh.load(dir .. "/bullet_teddy.obj", { scale = 0.0025 })
    assert(teddy and #tw == 0, tw and tw[1])
    assert(teddy:info().max_extent < 0.2)
    local box = graspsim.mesh.box{ size = { 0.1, 0.2, 0.3 } }
    assert(math.abs(box:info().volume - 0.006) < 1e-12)
    local missing, err = graspsim.mesh.load("/no/such/mesh.obj")
    assert(missing == nil and err:find("/no/such/mesh.obj"), err)
  )");
  lua_test_error("graspsim.mesh.load('x.obj', { scale = 'big' })", "scale");
  lua_test_error("graspsim.mesh.sphere{ radius = -1 }", "radius");
}

}  // namespace
}  // namespace gs::lua
