// graspsim.image: PNG contact sheets. Thin wrappers over image.h and render.h.
#include <graspsim/engine/image.h>
#include <graspsim/engine/render.h>
#include <graspsim/lua/bindings.h>
#include <graspsim/lua/lua_util.h>

namespace gs::lua {
namespace {

std::vector<std::string> image_strings(lua_State* L, int idx) {
  check_table(L, idx);
  std::vector<std::string> out;
  const lua_Integer n = static_cast<lua_Integer>(lua_rawlen(L, idx));
  for (lua_Integer i = 1; i <= n; ++i) {
    lua_rawgeti(L, idx, i);
    if (lua_type(L, -1) != LUA_TSTRING) throw ArgError(idx, "entry " + std::to_string(i) + " is not a string: " + describe_value(L, -1));
    out.emplace_back(lua_tostring(L, -1));
    lua_pop(L, 1);
  }
  return out;
}

// graspsim.image.contact_sheet(out_path, png_paths, labels, columns) -> true | nil, message
int l_image_contact_sheet(lua_State* L) {
  return fallible(L, [&] {
    const std::string out = check_string(L, 1);
    const std::vector<std::string> paths = image_strings(L, 2);
    const std::vector<std::string> labels = lua_isnoneornil(L, 3) ? std::vector<std::string>{} : image_strings(L, 3);
    const int columns = static_cast<int>(opt_integer(L, 4, 4));
    std::vector<Image> tiles;
    for (const std::string& p : paths) tiles.push_back(read_png(p));
    write_png(contact_sheet(tiles, labels, columns), out);
    lua_pushboolean(L, 1);
    return 1;
  });
}

// graspsim.image.renderer_started() -> whether this process has made a render context (after
// that, forked workers must not render: graspsim.parallel)
int l_image_renderer_started(lua_State* L) {
  lua_pushboolean(L, render_context_made() ? 1 : 0);
  return 1;
}

const luaL_Reg kImageFuncs[] = {
    {"contact_sheet", l_image_contact_sheet}, {"renderer_started", l_image_renderer_started}, {nullptr, nullptr}};

}  // namespace

void open_image(lua_State* L) { register_module(L, "image", kImageFuncs); }

}  // namespace gs::lua
