// Mesh properties: edge topology by vertex index, area, volume and centroids.
#include <graspsim/planner/error.h>
#include <graspsim/planner/mesh_properties.h>
#include <graspsim/planner/mesh_cache.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace gs {

namespace {

struct EdgeCounts {
  int boundary = 0;
  int nonmanifold = 0;
  int misoriented = 0;
};

// counts undirected edges by index with a compressed per-vertex bucket (no global sort):
// each edge is stored at its smaller vertex as (larger vertex, direction bit).
EdgeCounts count_edges(const TriangleMesh& mesh) {
  const std::size_t nv = mesh.vertices.size();
  std::vector<std::uint32_t> start(nv + 1, 0);
  for (const Eigen::Vector3i& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      if (a != b) ++start[static_cast<std::size_t>(std::min(a, b)) + 1];
    }
  }
  for (std::size_t i = 0; i < nv; ++i) start[i + 1] += start[i];
  std::vector<std::uint64_t> slots(start[nv]);
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
  for (const Eigen::Vector3i& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      if (a == b) continue;
      const auto lo = static_cast<std::size_t>(std::min(a, b));
      const std::uint64_t hi = static_cast<std::uint64_t>(std::max(a, b));
      slots[fill[lo]++] = (hi << 1) | (a < b ? 0u : 1u);
    }
  }
  EdgeCounts out;
  for (std::size_t v = 0; v < nv; ++v) {
    auto* first = slots.data() + start[v];
    auto* last = slots.data() + start[v + 1];
    std::sort(first, last);
    // runs of equal (slot >> 1) are uses of one undirected edge
    for (auto* p = first; p != last;) {
      auto* q = p;
      int forward = 0, backward = 0;
      while (q != last && (*q >> 1) == (*p >> 1)) {
        ((*q & 1u) ? backward : forward) += 1;
        ++q;
      }
      const int uses = forward + backward;
      if (uses == 1) ++out.boundary;
      if (uses > 2) ++out.nonmanifold;
      if (uses == 2 && forward != 1) ++out.misoriented;
      p = q;
    }
  }
  return out;
}

}  // namespace

MeshProperties mesh_properties(const TriangleMesh& mesh) {
  MeshProperties p;
  const int nv = static_cast<int>(mesh.vertices.size());
  p.num_vertices = nv;
  p.num_triangles = static_cast<int>(mesh.triangles.size());
  for (const Eigen::Vector3i& t : mesh.triangles) {
    GS_CHECK(t.minCoeff() >= 0 && t.maxCoeff() < nv);
  }
  if (nv == 0) return p;

  // bounding box over all vertices
  p.bbox_min = mesh.vertices[0];
  p.bbox_max = mesh.vertices[0];
  for (const Eigen::Vector3d& v : mesh.vertices) {
    p.bbox_min = p.bbox_min.cwiseMin(v);
    p.bbox_max = p.bbox_max.cwiseMax(v);
  }
  p.max_extent = (p.bbox_max - p.bbox_min).maxCoeff();

  const EdgeCounts edges = count_edges(mesh);
  p.boundary_edges = edges.boundary;
  p.nonmanifold_edges = edges.nonmanifold;
  p.misoriented_edges = edges.misoriented;
  p.closed = p.num_triangles > 0 && edges.boundary == 0;

  // area and volume integrals relative to o (bbox centre) for precision far from the origin:
  // tetrahedron (o, a, b, c) has signed volume a'.(b' x c')/6 and centroid o + (a'+b'+c')/4
  // (divergence theorem; primes are positions relative to o)
  const Eigen::Vector3d o = 0.5 * (p.bbox_min + p.bbox_max);
  double area = 0.0, volume = 0.0;
  Eigen::Vector3d area_moment = Eigen::Vector3d::Zero();
  Eigen::Vector3d volume_moment = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices[static_cast<std::size_t>(t[0])] - o;
    const Eigen::Vector3d b = mesh.vertices[static_cast<std::size_t>(t[1])] - o;
    const Eigen::Vector3d c = mesh.vertices[static_cast<std::size_t>(t[2])] - o;
    const Eigen::Vector3d abc = a + b + c;
    const double tri_area = 0.5 * (b - a).cross(c - a).norm();
    const double tet_volume = a.dot(b.cross(c)) / 6.0;
    area += tri_area;
    area_moment += tri_area * abc / 3.0;
    volume += tet_volume;
    volume_moment += tet_volume * abc / 4.0;
  }
  p.area = area;
  p.signed_volume = volume;
  if (area > 0.0) {
    p.area_centroid = o + area_moment / area;
  } else {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d& v : mesh.vertices) mean += v;
    p.area_centroid = mean / nv;
  }
  const double volume_floor = 1e-12 * p.max_extent * p.max_extent * p.max_extent;
  p.volume_centroid_valid = p.closed && std::abs(volume) > volume_floor;
  p.volume_centroid =
      p.volume_centroid_valid ? Eigen::Vector3d(o + volume_moment / volume) : p.area_centroid;
  return p;
}

std::shared_ptr<const MeshProperties> shared_mesh_properties(const TriangleMesh& mesh) {
  return mesh_cached<const MeshProperties>(
      mesh, [](const TriangleMesh& m) { return std::make_shared<const MeshProperties>(mesh_properties(m)); });
}

}  // namespace gs
