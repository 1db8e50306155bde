// graspsim.mesh: triangle meshes (graspsim.Mesh objects): loading, primitives, properties.
// Thin wrappers over mesh_io.h, mesh_primitives.h, mesh_properties.h and mesh_simplify.h;
// metres.
#include <graspsim/lua/bindings.h>
#include <graspsim/lua/lua_util.h>
#include <graspsim/planner/mesh_io.h>
#include <graspsim/planner/mesh_primitives.h>
#include <graspsim/planner/mesh_properties.h>
#include <graspsim/planner/mesh_simplify.h>

#include <Eigen/Geometry>

#include <memory>

namespace gs::lua {
namespace {

constexpr const char* kMeshClass = "graspsim.Mesh";

void mesh_push(lua_State* L, TriangleMesh mesh) {
  push_object(L, kMeshClass, std::make_shared<const TriangleMesh>(std::move(mesh)));
}

// graspsim.mesh.load(path [, {scale = s}]) -> mesh, warnings | nil, message
int l_mesh_load(lua_State* L) {
  return fallible(L, [&] {
    const std::string path = check_string(L, 1);
    check_options(L, 2, {"scale"});
    MeshLoadOptions options;
    options.scale = opt_number(L, 2, "scale", 1.0);
    MeshLoadResult r = load_mesh(path, options);
    mesh_push(L, std::move(r.mesh));
    lua_createtable(L, static_cast<int>(r.warnings.size()), 0);
    for (size_t i = 0; i < r.warnings.size(); ++i) {
      lua_pushstring(L, r.warnings[i].c_str());
      lua_rawseti(L, -2, static_cast<lua_Integer>(i + 1));
    }
    return 2;
  });
}

// graspsim.mesh.box{size = {x, y, z}}, sphere{radius = r}, cylinder{radius, height},
// capsule{radius, length}; each takes an optional name
int l_mesh_box(lua_State* L) {
  return guarded(L, [&] {
    check_options(L, 1, {"size", "name"});
    mesh_push(L, make_box(opt_vec3(L, 1, "size", Eigen::Vector3d(0.05, 0.05, 0.05)), opt_string(L, 1, "name", "box")));
    return 1;
  });
}

int l_mesh_sphere(lua_State* L) {
  return guarded(L, [&] {
    check_options(L, 1, {"radius", "subdivisions", "name"});
    mesh_push(L, make_sphere(opt_number(L, 1, "radius", 0.03),
                             static_cast<int>(opt_integer(L, 1, "subdivisions", 3)),
                             opt_string(L, 1, "name", "sphere")));
    return 1;
  });
}

int l_mesh_cylinder(lua_State* L) {
  return guarded(L, [&] {
    check_options(L, 1, {"radius", "height", "segments", "name"});
    mesh_push(L, make_cylinder(opt_number(L, 1, "radius", 0.02), opt_number(L, 1, "height", 0.1),
                               static_cast<int>(opt_integer(L, 1, "segments", 32)),
                               opt_string(L, 1, "name", "cylinder")));
    return 1;
  });
}

int l_mesh_capsule(lua_State* L) {
  return guarded(L, [&] {
    check_options(L, 1, {"radius", "length", "name"});
    mesh_push(L, make_capsule(opt_number(L, 1, "radius", 0.02), opt_number(L, 1, "length", 0.1), 32, 8,
                              opt_string(L, 1, "name", "capsule")));
    return 1;
  });
}

// mesh:info() -> {name, num_vertices, num_triangles, closed, boundary_edges, area, volume,
// centroid, bbox_min, bbox_max, max_extent}
int m_mesh_info(lua_State* L) {
  return guarded(L, [&] {
    const TriangleMesh& mesh = check_object<const TriangleMesh>(L, 1, kMeshClass);
    const MeshProperties p = mesh_properties(mesh);
    lua_createtable(L, 0, 12);
    lua_pushstring(L, mesh.name.c_str());
    lua_setfield(L, -2, "name");
    lua_pushinteger(L, p.num_vertices);
    lua_setfield(L, -2, "num_vertices");
    lua_pushinteger(L, p.num_triangles);
    lua_setfield(L, -2, "num_triangles");
    lua_pushboolean(L, p.closed);
    lua_setfield(L, -2, "closed");
    lua_pushinteger(L, p.boundary_edges);
    lua_setfield(L, -2, "boundary_edges");
    lua_pushnumber(L, p.area);
    lua_setfield(L, -2, "area");
    lua_pushnumber(L, p.signed_volume);
    lua_setfield(L, -2, "volume");
    push_vec3(L, p.closed ? p.volume_centroid : p.area_centroid);
    lua_setfield(L, -2, "centroid");
    push_vec3(L, p.bbox_min);
    lua_setfield(L, -2, "bbox_min");
    push_vec3(L, p.bbox_max);
    lua_setfield(L, -2, "bbox_max");
    lua_pushnumber(L, p.max_extent);
    lua_setfield(L, -2, "max_extent");
    return 1;
  });
}

const luaL_Reg kMeshFuncs[] = {{"load", l_mesh_load},         {"box", l_mesh_box},
                               {"sphere", l_mesh_sphere},     {"cylinder", l_mesh_cylinder},
                               {"capsule", l_mesh_capsule},   {nullptr, nullptr}};

// mesh:bounds([X]) -> {min = {x, y, z}, max = {x, y, z}}: the box of the vertices mapped by
// the transform X (default the identity), e.g. the object's box in a placed orientation
int m_mesh_bounds(lua_State* L) {
  return guarded(L, [&] {
    const TriangleMesh& mesh = check_object<const TriangleMesh>(L, 1, kMeshClass);
    const Eigen::Isometry3d X = lua_isnoneornil(L, 2) ? Eigen::Isometry3d::Identity() : check_transform(L, 2);
    if (mesh.vertices.empty()) throw ArgError(1, "mesh '" + mesh.name + "' has no vertices");
    Eigen::AlignedBox3d box;
    for (const Eigen::Vector3d& v : mesh.vertices) box.extend(X * v);
    lua_createtable(L, 0, 2);
    push_vec3(L, box.min());
    lua_setfield(L, -2, "min");
    push_vec3(L, box.max());
    lua_setfield(L, -2, "max");
    return 1;
  });
}

// mesh:simplify([{max_triangles, max_error}]) -> mesh, {simplified, triangles_before,
// triangles, error} (planner/mesh_simplify.h; the mesh itself when within the budget)
int m_mesh_simplify(lua_State* L) {
  return guarded(L, [&] {
    const std::shared_ptr<const TriangleMesh> mesh = check_shared<const TriangleMesh>(L, 1, kMeshClass);
    SimplifyOptions o;
    read_options(L, 2, {{"max_triangles", &o.max_triangles}, {"max_error", &o.max_error}});
    SimplifyResult r = simplify_mesh(*mesh, o);
    const auto triangles = static_cast<lua_Integer>(r.mesh.triangles.size());
    if (r.simplified) {
      mesh_push(L, std::move(r.mesh));
    } else {
      lua_pushvalue(L, 1);
    }
    lua_createtable(L, 0, 4);
    lua_pushboolean(L, r.simplified);
    lua_setfield(L, -2, "simplified");
    set_integer(L, "triangles_before", r.triangles_before);
    set_integer(L, "triangles", triangles);
    set_number(L, "error", r.error);
    return 2;
  });
}

const luaL_Reg kMeshMethods[] = {
    {"info", m_mesh_info}, {"bounds", m_mesh_bounds}, {"simplify", m_mesh_simplify}, {nullptr, nullptr}};

}  // namespace

std::shared_ptr<const TriangleMesh> check_mesh_shared(lua_State* L, int idx) {
  return check_shared<const TriangleMesh>(L, idx, kMeshClass);
}

void open_mesh(lua_State* L) {
  define_class<const TriangleMesh>(L, kMeshClass, kMeshMethods);
  register_module(L, "mesh", kMeshFuncs);
}

}  // namespace gs::lua
