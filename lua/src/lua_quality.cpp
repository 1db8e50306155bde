// graspsim.quality: Ferrari-Canny grasp quality. Thin wrappers over quality.h,
// quality_jsonl.h and contacts.h (contacts taken from a World).
#include <graspsim/engine/contacts.h>
#include <graspsim/lua/bindings.h>
#include <graspsim/lua/lua_util.h>
#include <graspsim/planner/quality.h>
#include <graspsim/planner/quality_jsonl.h>

#include <fstream>
#include <iostream>
#include <memory>

namespace gs::lua {

std::shared_ptr<const TriangleMesh> check_mesh_shared(lua_State* L, int idx);

namespace {

// an array of {p = {x, y, z}, n = {x, y, z}} at idx
std::vector<Contact> quality_check_contacts(lua_State* L, int idx) {
  check_table(L, idx);
  std::vector<Contact> out;
  const lua_Integer n = static_cast<lua_Integer>(lua_rawlen(L, idx));
  for (lua_Integer i = 1; i <= n; ++i) {
    lua_rawgeti(L, idx, i);
    const int c = lua_gettop(L);
    if (!lua_istable(L, c)) throw ArgError(idx, "contact " + std::to_string(i) + " is not a table");
    Contact k;
    for (const char* field : {"p", "n"}) {
      lua_getfield(L, c, field);
      if (!lua_istable(L, -1))
        throw ArgError(idx, "contact " + std::to_string(i) + " field '" + field +
                                "' must be {x, y, z}, got " + describe_value(L, -1));
      const Eigen::Vector3d v = check_vec3(L, lua_gettop(L));
      (field[0] == 'p' ? k.p : k.n) = v;
      lua_pop(L, 1);
    }
    lua_pop(L, 1);
    out.push_back(k);
  }
  return out;
}

void quality_push_result(lua_State* L, const QualityResult& r) {
  lua_createtable(L, 0, 10);
  lua_pushstring(L, to_string(r.status));
  lua_setfield(L, -2, "status");
  lua_pushnumber(L, r.epsilon);
  lua_setfield(L, -2, "epsilon");
  lua_pushnumber(L, r.signed_distance);
  lua_setfield(L, -2, "signed_distance");
  lua_pushboolean(L, r.force_closure);
  lua_setfield(L, -2, "force_closure");
  if (r.volume) {
    lua_pushnumber(L, *r.volume);
    lua_setfield(L, -2, "volume");
  }
  push_vector(L, r.weakest_direction);
  lua_setfield(L, -2, "weakest_direction");
  push_vec3(L, r.com);
  lua_setfield(L, -2, "com");
  lua_pushnumber(L, r.torque_scale);
  lua_setfield(L, -2, "torque_scale");
  lua_pushstring(L, r.message.c_str());
  lua_setfield(L, -2, "message");
  lua_pushnumber(L, r.time_ms);
  lua_setfield(L, -2, "time_ms");
}

// graspsim.quality.grasp(contacts [, {mu, edges, com, torque_scale, planar, volume, object}])
// -> result table (status "ok" | "degenerate" | "failed"; a failed computation is a status)
int l_quality_grasp(lua_State* L) {
  return guarded(L, [&] {
    const std::vector<Contact> contacts = quality_check_contacts(L, 1);
    check_options(L, 2, {"mu", "edges", "torsional", "com", "torque_scale", "planar", "volume", "object"});
    QualityOptions o;
    o.mu = opt_number(L, 2, "mu", o.mu);
    o.edges = static_cast<int>(opt_integer(L, 2, "edges", o.edges));
    o.torsional = opt_number(L, 2, "torsional", o.torsional);
    if (has_option(L, 2, "com")) o.com = opt_vec3(L, 2, "com", Eigen::Vector3d::Zero());
    if (has_option(L, 2, "torque_scale")) o.torque_scale = opt_number(L, 2, "torque_scale", 1.0);
    o.planar = opt_boolean(L, 2, "planar", false);
    o.compute_volume = opt_boolean(L, 2, "volume", false);
    if (has_option(L, 2, "object")) {
      lua_getfield(L, 2, "object");
      const auto mesh = check_mesh_shared(L, lua_gettop(L));
      lua_pop(L, 1);
      quality_push_result(L, grasp_quality(contacts, o, *mesh));
    } else {
      quality_push_result(L, grasp_quality(contacts, o));
    }
    return 1;
  });
}

// graspsim.quality.world_contacts(world, hand, object [, {tolerance, merge_radius,
// manifolds, sensors}]) -> array of {p, n, penetration, link, link_name, source, force}
int l_quality_world_contacts(lua_State* L) {
  return guarded(L, [&] {
    World& w = check_object<World>(L, 1, "graspsim.World");
    const int hand = static_cast<int>(check_integer(L, 2)) - 1;
    const int object = static_cast<int>(check_integer(L, 3)) - 1;
    check_options(L, 4, {"tolerance", "merge_radius", "manifolds", "sensors"});
    ContactOptions o;
    o.touch_tolerance = opt_number(L, 4, "tolerance", o.touch_tolerance);
    o.merge_radius = opt_number(L, 4, "merge_radius", o.merge_radius);
    o.use_manifolds = opt_boolean(L, 4, "manifolds", o.use_manifolds);
    o.use_sensors = opt_boolean(L, 4, "sensors", o.use_sensors);
    const std::vector<WorldContact> cs = world_contacts(w, hand, object, o);
    lua_createtable(L, static_cast<int>(cs.size()), 0);
    for (size_t i = 0; i < cs.size(); ++i) {
      const WorldContact& c = cs[i];
      lua_createtable(L, 0, 7);
      push_vec3(L, c.p_W);
      lua_setfield(L, -2, "p");
      push_vec3(L, c.n_W);
      lua_setfield(L, -2, "n");
      lua_pushnumber(L, c.penetration);
      lua_setfield(L, -2, "penetration");
      lua_pushinteger(L, c.link + 1);
      lua_setfield(L, -2, "link");
      lua_pushstring(L, c.link_name.c_str());
      lua_setfield(L, -2, "link_name");
      lua_pushstring(L, contact_source_name(c.source));
      lua_setfield(L, -2, "source");
      lua_pushnumber(L, c.normal_force);
      lua_setfield(L, -2, "force");
      lua_rawseti(L, -2, static_cast<lua_Integer>(i + 1));
    }
    return 1;
  });
}

// graspsim.quality.jsonl(path | "-") -> exit code (0, or 2 on bad input; messages on stderr,
// results on stdout as JSON Lines). a missing file returns nil, message.
int l_quality_jsonl(lua_State* L) {
  return fallible(L, [&] {
    const std::string path = check_string(L, 1);
    int rc = 0;
    if (path == "-") {
      rc = run_quality_jsonl(std::cin, std::cout, std::cerr);
    } else {
      std::ifstream in(path);
      if (!in) throw InputError("quality: cannot open '" + path + "'");
      rc = run_quality_jsonl(in, std::cout, std::cerr);
    }
    std::cout.flush();
    lua_pushinteger(L, rc);
    return 1;
  });
}

const luaL_Reg kQualityFuncs[] = {{"grasp", l_quality_grasp},
                                  {"world_contacts", l_quality_world_contacts},
                                  {"jsonl", l_quality_jsonl},
                                  {nullptr, nullptr}};

}  // namespace

void open_quality(lua_State* L) { register_module(L, "quality", kQualityFuncs); }

}  // namespace gs::lua
