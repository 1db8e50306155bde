// Primitive meshes: box, icosphere, capped cylinder, capsule.
#include <graspsim/planner/error.h>
#include <graspsim/planner/mesh_primitives.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <sstream>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

namespace gs {

namespace {

std::string quote(double x) {
  std::ostringstream s;
  s.precision(17);
  s << x;
  return "'" + s.str() + "'";
}

void require_positive(const char* fn, const char* what, double x) {
  if (!std::isfinite(x) || x <= 0.0) {
    throw InputError(std::string(fn) + ": " + what + " " + quote(x) + " must be finite and > 0");
  }
}

void require_range(const char* fn, const char* what, int x, int lo, int hi) {
  if (x < lo || x > hi) {
    throw InputError(std::string(fn) + ": " + what + " '" + std::to_string(x) + "' must be in [" +
                     std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
}

// every shape here is convex and contains the origin, so a triangle faces outward exactly when
// its normal points away from the origin; this fixes the winding once, by construction
void orient_outward_convex(TriangleMesh& mesh) {
  for (Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[static_cast<std::size_t>(t[0])];
    const Eigen::Vector3d& b = mesh.vertices[static_cast<std::size_t>(t[1])];
    const Eigen::Vector3d& c = mesh.vertices[static_cast<std::size_t>(t[2])];
    if ((b - a).cross(c - a).dot(a + b + c) < 0.0) std::swap(t[1], t[2]);
  }
}

int add_vertex(TriangleMesh& mesh, const Eigen::Vector3d& p) {
  mesh.vertices.push_back(p);
  return static_cast<int>(mesh.vertices.size()) - 1;
}

}  // namespace

TriangleMesh make_box(const Eigen::Vector3d& size, const std::string& name) {
  for (int k = 0; k < 3; ++k) require_positive("make_box", "size", size[k]);
  TriangleMesh mesh;
  mesh.name = name;
  // vertex i has corner bits (x, y, z) = (i & 1, i & 2, i & 4)
  for (int i = 0; i < 8; ++i) {
    mesh.vertices.emplace_back((i & 1) ? 0.5 * size.x() : -0.5 * size.x(),
                               (i & 2) ? 0.5 * size.y() : -0.5 * size.y(),
                               (i & 4) ? 0.5 * size.z() : -0.5 * size.z());
  }
  // each face as a quad with corners in cyclic order, split along its first diagonal
  const int quads[6][4] = {{0, 2, 6, 4}, {1, 5, 7, 3}, {0, 4, 5, 1},
                           {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 6, 7, 5}};
  for (const auto& q : quads) {
    mesh.triangles.emplace_back(q[0], q[1], q[2]);
    mesh.triangles.emplace_back(q[0], q[2], q[3]);
  }
  orient_outward_convex(mesh);
  return mesh;
}

TriangleMesh make_sphere(double radius, int subdivisions, const std::string& name) {
  require_positive("make_sphere", "radius", radius);
  require_range("make_sphere", "subdivisions", subdivisions, 0, 7);
  TriangleMesh mesh;
  mesh.name = name;
  // regular icosahedron: cyclic permutations of (0, +-1, +-phi)
  const double phi = std::numbers::phi;
  const double ico[12][3] = {{-1, phi, 0}, {1, phi, 0}, {-1, -phi, 0}, {1, -phi, 0},
                             {0, -1, phi}, {0, 1, phi}, {0, -1, -phi}, {0, 1, -phi},
                             {phi, 0, -1}, {phi, 0, 1}, {-phi, 0, -1}, {-phi, 0, 1}};
  for (const auto& v : ico) {
    mesh.vertices.push_back(radius * Eigen::Vector3d(v[0], v[1], v[2]).normalized());
  }
  const int faces[20][3] = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                            {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                            {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                            {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (const auto& f : faces) mesh.triangles.emplace_back(f[0], f[1], f[2]);
  orient_outward_convex(mesh);

  // each subdivision splits a triangle into four; edge midpoints are shared through a map
  // keyed by the (smaller, larger) vertex pair and pushed out onto the sphere
  for (int s = 0; s < subdivisions; ++s) {
    std::unordered_map<std::uint64_t, int> midpoint;
    auto mid = [&](int a, int b) {
      const std::uint64_t key = (static_cast<std::uint64_t>(std::min(a, b)) << 32) |
                                static_cast<std::uint64_t>(std::max(a, b));
      auto it = midpoint.find(key);
      if (it != midpoint.end()) return it->second;
      const Eigen::Vector3d m =
          mesh.vertices[static_cast<std::size_t>(a)] + mesh.vertices[static_cast<std::size_t>(b)];
      const int id = add_vertex(mesh, radius * m.normalized());
      midpoint.emplace(key, id);
      return id;
    };
    std::vector<Eigen::Vector3i> next;
    next.reserve(4 * mesh.triangles.size());
    for (const Eigen::Vector3i& t : mesh.triangles) {
      const int ab = mid(t[0], t[1]), bc = mid(t[1], t[2]), ca = mid(t[2], t[0]);
      next.emplace_back(t[0], ab, ca);
      next.emplace_back(t[1], bc, ab);
      next.emplace_back(t[2], ca, bc);
      next.emplace_back(ab, bc, ca);
    }
    mesh.triangles = std::move(next);
  }
  return mesh;
}

TriangleMesh make_cylinder(double radius, double height, int segments, const std::string& name) {
  require_positive("make_cylinder", "radius", radius);
  require_positive("make_cylinder", "height", height);
  require_range("make_cylinder", "segments", segments, 3, 4096);
  TriangleMesh mesh;
  mesh.name = name;
  const int n = segments;
  // bottom ring 0..n-1, top ring n..2n-1, bottom centre 2n, top centre 2n+1
  for (int ring = 0; ring < 2; ++ring) {
    const double z = ring == 0 ? -0.5 * height : 0.5 * height;
    for (int i = 0; i < n; ++i) {
      const double a = 2.0 * std::numbers::pi * i / n;
      mesh.vertices.emplace_back(radius * std::cos(a), radius * std::sin(a), z);
    }
  }
  const int bottom = add_vertex(mesh, Eigen::Vector3d(0, 0, -0.5 * height));
  const int top = add_vertex(mesh, Eigen::Vector3d(0, 0, 0.5 * height));
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    mesh.triangles.emplace_back(i, j, n + j);
    mesh.triangles.emplace_back(i, n + j, n + i);
    mesh.triangles.emplace_back(bottom, j, i);
    mesh.triangles.emplace_back(top, n + i, n + j);
  }
  orient_outward_convex(mesh);
  return mesh;
}

TriangleMesh make_capsule(double radius, double length, int segments, int rings,
                          const std::string& name) {
  require_positive("make_capsule", "radius", radius);
  if (!std::isfinite(length) || length < 0.0) {
    throw InputError("make_capsule: length " + quote(length) + " must be finite and >= 0");
  }
  require_range("make_capsule", "segments", segments, 3, 4096);
  require_range("make_capsule", "rings", rings, 1, 1024);
  TriangleMesh mesh;
  mesh.name = name;
  const int n = segments;
  const double half = 0.5 * length;

  // latitude rings from top to bottom (poles excluded): the top hemisphere ends at its equator
  // z = +half, the bottom one starts at z = -half; with length 0 the two equators are one ring
  struct Ring {
    double z, rho;
  };
  std::vector<Ring> ring_list;
  for (int j = 1; j <= rings; ++j) {
    const double polar = 0.5 * std::numbers::pi * j / rings;
    ring_list.push_back({half + radius * std::cos(polar), radius * std::sin(polar)});
  }
  for (int j = length > 0.0 ? rings : rings - 1; j >= 1; --j) {
    const double polar = 0.5 * std::numbers::pi * j / rings;
    ring_list.push_back({-half - radius * std::cos(polar), radius * std::sin(polar)});
  }
  const int top = add_vertex(mesh, Eigen::Vector3d(0, 0, half + radius));
  for (const Ring& r : ring_list) {
    for (int i = 0; i < n; ++i) {
      const double a = 2.0 * std::numbers::pi * i / n;
      mesh.vertices.emplace_back(r.rho * std::cos(a), r.rho * std::sin(a), r.z);
    }
  }
  const int bottom = add_vertex(mesh, Eigen::Vector3d(0, 0, -half - radius));
  const int num_rings = static_cast<int>(ring_list.size());
  auto at = [&](int ring, int i) { return 1 + ring * n + (i % n); };
  for (int i = 0; i < n; ++i) {
    mesh.triangles.emplace_back(top, at(0, i), at(0, i + 1));
    for (int r = 0; r + 1 < num_rings; ++r) {
      mesh.triangles.emplace_back(at(r, i), at(r + 1, i), at(r + 1, i + 1));
      mesh.triangles.emplace_back(at(r, i), at(r + 1, i + 1), at(r, i + 1));
    }
    mesh.triangles.emplace_back(bottom, at(num_rings - 1, i + 1), at(num_rings - 1, i));
  }
  orient_outward_convex(mesh);
  return mesh;
}

}  // namespace gs
