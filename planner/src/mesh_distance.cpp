// Point-to-mesh distance through an axis-aligned bounding-box tree over the triangles.
//
// closest point: exact point-triangle closest point (region tests on the barycentric
// coordinates, as in Ericson, "Real-Time Collision Detection", 2005, s5.1.5), best-first
// descent of the tree pruned by the point-box distance.
// normal: the angle-weighted pseudo-normal of the closest feature (Baerentzen & Aanaes 2005):
// the face normal inside a face, the sum of the two face normals on an edge, the
// angle-weighted sum around a vertex. features are identified by vertex index, so the two
// vertices of a scan's "pinch pair" keep their own fans.
// inside: the winding number along a ray (sum of +1 for every exit and -1 for every entry
// through a triangle). for a closed, outward-wound mesh it is 1 inside and 0 outside, also at
// pinch vertices (no welding by position is involved) and for overlapping closed parts (2 in
// the overlap). a ray that grazes an edge, a vertex or a face plane is discarded and another
// direction is tried; the pseudo-normal sign is the last resort.
// distance grid (bounds, built on first use): nodes within the covering radius g = h sqrt(3)/2
// of the surface get exact distances (each triangle visits the nodes of its box grown by g);
// every surface point is within g of its nearest node, which is then such a "band" node, so
// for any other node y, d(y) >= max(g, dist(y, band) - g), with dist(y, band) the exact
// Euclidean distance transform of the band nodes (Felzenszwalb & Huttenlocher, "Distance
// transforms of sampled functions", 2012: lower envelope of parabolas, one axis at a time).
// the upper bound of a node is its exact distance to the closest triangle of its nearest band
// node. between nodes, d is 1-Lipschitz: d(p) is within |p - c| of d(c) for each cell corner
// c. the side (closed meshes): two face-adjacent non-band nodes are more than h/2 from the
// surface, so the segment between them does not cross it; each face-connected region of
// non-band nodes has one side, found by one inside() test.
#include <graspsim/planner/mesh_distance.h>
#include <graspsim/planner/mesh_cache.h>

#include <graspsim/planner/error.h>
#include <graspsim/planner/mesh_properties.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <mutex>
#include <numeric>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace gs {

namespace {

using Eigen::Vector3d;

struct Node {
  Vector3d lo, hi;
  int first = 0;  // leaf: first index into order; inner: index of the left child
  int count = 0;  // > 0: leaf with count triangles; 0: inner node (children first, first + 1)
};

// closest-feature codes: 0 face, 1..3 vertex a/b/c, 4 edge ab, 5 edge bc, 6 edge ca
struct TriangleClosest {
  Vector3d point;
  int feature = 0;
};

// closest point on triangle abc to p (Ericson s5.1.5, written for region codes). degenerate
// triangles (zero area) fall through to the edge regions because every barycentric
// denominator is tested before dividing.
TriangleClosest closest_on_triangle(const Vector3d& p, const Vector3d& a, const Vector3d& b,
                                    const Vector3d& c) {
  const Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return {a, 1};
  const Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return {b, 2};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 && d1 - d3 > 0.0) {
    return {a + (d1 / (d1 - d3)) * ab, 4};
  }
  const Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return {c, 3};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 && d2 - d6 > 0.0) {
    return {a + (d2 / (d2 - d6)) * ac, 6};
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 && (d4 - d3) + (d5 - d6) > 0.0) {
    return {b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b), 5};
  }
  const double sum = va + vb + vc;
  if (sum > 0.0) {
    const double v = vb / sum, w = vc / sum;
    return {a + v * ab + w * ac, 0};
  }
  // degenerate (collinear) triangle not caught above: closest of the three edges
  auto seg = [&](const Vector3d& s0, const Vector3d& s1) {
    const Vector3d e = s1 - s0;
    const double l2 = e.squaredNorm();
    const double t = l2 > 0.0 ? std::clamp((p - s0).dot(e) / l2, 0.0, 1.0) : 0.0;
    return Vector3d(s0 + t * e);
  };
  TriangleClosest best{seg(a, b), 4};
  const Vector3d q5 = seg(b, c), q6 = seg(c, a);
  if ((q5 - p).squaredNorm() < (best.point - p).squaredNorm()) best = {q5, 5};
  if ((q6 - p).squaredNorm() < (best.point - p).squaredNorm()) best = {q6, 6};
  return best;
}

double box_distance2(const Node& n, const Vector3d& p) {
  double d2 = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double e = std::max({n.lo[k] - p[k], 0.0, p[k] - n.hi[k]});
    d2 += e * e;
  }
  return d2;
}

uint64_t edge_key(int i, int j) {
  if (i > j) std::swap(i, j);
  return (static_cast<uint64_t>(static_cast<uint32_t>(i)) << 32) | static_cast<uint32_t>(j);
}

// ray directions for the winding test: unit vectors in general position (no axis, no simple
// ratio), so that grazing hits on axis-aligned meshes are unlikely
const std::array<Vector3d, 7>& ray_directions() {
  static const std::array<Vector3d, 7> dirs = [] {
    std::array<Vector3d, 7> d = {Vector3d(0.5773, 0.6143, 0.5379), Vector3d(-0.3127, 0.8311, -0.4597),
                                 Vector3d(0.7213, -0.2917, 0.6283), Vector3d(-0.6551, -0.5233, 0.5449),
                                 Vector3d(0.1879, -0.7417, -0.6437), Vector3d(-0.8297, 0.2213, 0.5126),
                                 Vector3d(0.4421, 0.3719, -0.8161)};
    for (auto& v : d) v.normalize();
    return d;
  }();
  return dirs;
}

}  // namespace

// rounding slack of the grid's bounds (m): the stored node bounds are rounded outward
// already; this covers the rounding of the Lipschitz sums
constexpr double kGridSlack = 1e-9;

struct MeshDistance::Impl {
  std::vector<Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;
  std::vector<Vector3d> face_normals;               // unit (zero for degenerate faces)
  std::vector<Vector3d> vertex_normals;             // angle-weighted, unit
  std::vector<std::array<Vector3d, 3>> edge_normals;  // per triangle: ab, bc, ca (unit)
  std::vector<int> order;                           // triangle indices in leaf order
  std::vector<Node> nodes;
  bool is_closed = false;
  double scale = 1.0;  // bbox diagonal, for tolerances
  Vector3d bbox_lo = Vector3d::Zero(), bbox_hi = Vector3d::Zero();
  // the voxel classification for inside() (closed meshes, built on first use): per cell
  // 0 = touched by a triangle's box (ray cast needed), 1 = outside, 2 = inside
  mutable std::once_flag voxels_once;
  mutable std::vector<uint8_t> voxels;
  mutable Vector3d voxel_lo = Vector3d::Zero();
  mutable double voxel_h = 1.0;
  mutable int voxel_dims[3] = {0, 0, 0};

  void build_voxels() const;

  // the distance grid (built on first use), node (x, y, z) at origin + h (x, y, z), index
  // (x n1 + y) n2 + z
  struct Grid {
    Vector3d origin = Vector3d::Zero();
    double h = 1.0;
    double band = 0.0;  // g: nodes with d <= g have exact values
    int n[3] = {0, 0, 0};
    std::vector<float> lower;   // lower bound of the distance of each node (exact in the band)
    std::vector<int32_t> tri;   // the closest triangle (band nodes) or a near one
    std::vector<int8_t> side;         // +1 outside, -1 inside, 0 unknown
  };
  mutable std::once_flag grid_once;
  mutable std::atomic<bool> grid_ready{false};  // (std::call_once costs tens of instructions)
  mutable Grid grid;
  void build_grid() const;
  const Grid& get_grid() const {
    if (!grid_ready.load(std::memory_order_acquire)) {
      std::call_once(grid_once, [this] {
        build_grid();
        grid_ready.store(true, std::memory_order_release);
      });
    }
    return grid;
  }
  // the eight nodes of p's cell and their distances to p; false outside the grid
  struct Corners {
    size_t j[8];
    double r[8];
  };
  bool grid_corners(const Vector3d& p, Corners* c) const;
  // the closest point to p on the candidate triangles of the corners (squared distance; inf
  // and best_tri = -1 when there is none)
  double candidate_closest(const Vector3d& p, const Corners& c, int* best_tri, TriangleClosest* best) const;
  bool inside_of(const Vector3d& p) const;
  // the index of the grid node nearest to p (clamped to the grid)
  size_t nearest_node(const Vector3d& p) const {
    const Grid& G = grid;
    size_t j = 0;
    for (int k = 0; k < 3; ++k) {
      const double t = std::clamp((p[k] - G.origin[k]) / G.h + 0.5, 0.0, static_cast<double>(G.n[k] - 1));
      j = j * static_cast<size_t>(G.n[k]) + static_cast<size_t>(t);
    }
    return j;
  }
  bool grid_proves_above(const Vector3d& p, double value, bool outside_only, bool inclusive) const;
  // squared distance from p to the mesh's bounding box
  double bbox_distance2(const Vector3d& p) const;
  MeshDistanceResult result(const Vector3d& p, double best2, int tri, const TriangleClosest& c) const;

  void build(int node, int first, int count, std::vector<Vector3d>& centroids);
  void closest(const Vector3d& p, double bound2, double* best2, int* best_tri,
               TriangleClosest* best) const;
  // winding number along direction d; false when the ray grazed a feature (result unusable)
  bool winding(const Vector3d& p, const Vector3d& d, int* w) const;
};

void MeshDistance::Impl::build(int node, int first, int count, std::vector<Vector3d>& centroids) {
  Node& n = nodes[static_cast<size_t>(node)];
  n.lo = Vector3d::Constant(std::numeric_limits<double>::infinity());
  n.hi = -n.lo;
  for (int i = first; i < first + count; ++i) {
    const Eigen::Vector3i& t = triangles[static_cast<size_t>(order[static_cast<size_t>(i)])];
    for (int k = 0; k < 3; ++k) {
      n.lo = n.lo.cwiseMin(vertices[static_cast<size_t>(t[k])]);
      n.hi = n.hi.cwiseMax(vertices[static_cast<size_t>(t[k])]);
    }
  }
  constexpr int kLeafSize = 4;
  if (count <= kLeafSize) {
    n.first = first;
    n.count = count;
    return;
  }
  // median split of the triangle centroids along the longest axis of their extent
  Vector3d clo = Vector3d::Constant(std::numeric_limits<double>::infinity()), chi = -clo;
  for (int i = first; i < first + count; ++i) {
    clo = clo.cwiseMin(centroids[static_cast<size_t>(order[static_cast<size_t>(i)])]);
    chi = chi.cwiseMax(centroids[static_cast<size_t>(order[static_cast<size_t>(i)])]);
  }
  int axis = 0;
  (chi - clo).maxCoeff(&axis);
  const int half = count / 2;
  std::nth_element(order.begin() + first, order.begin() + first + half, order.begin() + first + count,
                   [&](int x, int y) {
                     return centroids[static_cast<size_t>(x)][axis] < centroids[static_cast<size_t>(y)][axis];
                   });
  const int left = static_cast<int>(nodes.size());
  nodes.emplace_back();
  nodes.emplace_back();
  nodes[static_cast<size_t>(node)].first = left;
  nodes[static_cast<size_t>(node)].count = 0;
  build(left, first, half, centroids);
  build(left + 1, first + half, count - half, centroids);
}

void MeshDistance::Impl::closest(const Vector3d& p, double bound2, double* best2, int* best_tri,
                                 TriangleClosest* best) const {
  *best2 = bound2;
  *best_tri = -1;
  int stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& n = nodes[static_cast<size_t>(stack[--top])];
    if (box_distance2(n, p) >= *best2) continue;
    if (n.count > 0) {
      for (int i = n.first; i < n.first + n.count; ++i) {
        const int ti = order[static_cast<size_t>(i)];
        const Eigen::Vector3i& t = triangles[static_cast<size_t>(ti)];
        const TriangleClosest c = closest_on_triangle(p, vertices[static_cast<size_t>(t[0])],
                                                      vertices[static_cast<size_t>(t[1])],
                                                      vertices[static_cast<size_t>(t[2])]);
        const double d2 = (c.point - p).squaredNorm();
        if (d2 < *best2) {
          *best2 = d2;
          *best_tri = ti;
          *best = c;
        }
      }
      continue;
    }
    // push the farther child first so that the nearer one is searched first
    const double dl = box_distance2(nodes[static_cast<size_t>(n.first)], p);
    const double dr = box_distance2(nodes[static_cast<size_t>(n.first + 1)], p);
    GS_CHECK(top + 2 <= 128);
    if (dl < dr) {
      if (dr < *best2) stack[top++] = n.first + 1;
      if (dl < *best2) stack[top++] = n.first;
    } else {
      if (dl < *best2) stack[top++] = n.first;
      if (dr < *best2) stack[top++] = n.first + 1;
    }
  }
}

bool MeshDistance::Impl::winding(const Vector3d& p, const Vector3d& d, int* w) const {
  const Vector3d inv(1.0 / d.x(), 1.0 / d.y(), 1.0 / d.z());
  const double eps_bary = 1e-9;
  const double eps_t = 1e-12 * scale;
  int sum = 0;
  int stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& n = nodes[static_cast<size_t>(stack[--top])];
    // slab test against the ray t >= 0
    double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 3; ++k) {
      double ta = (n.lo[k] - p[k]) * inv[k], tb = (n.hi[k] - p[k]) * inv[k];
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
    }
    if (t0 > t1 * (1.0 + 1e-12) + eps_t) continue;
    if (n.count == 0) {
      GS_CHECK(top + 2 <= 128);
      stack[top++] = n.first;
      stack[top++] = n.first + 1;
      continue;
    }
    for (int i = n.first; i < n.first + n.count; ++i) {
      const int ti = order[static_cast<size_t>(i)];
      const Eigen::Vector3i& t = triangles[static_cast<size_t>(ti)];
      const Vector3d& a = vertices[static_cast<size_t>(t[0])];
      const Vector3d e1 = vertices[static_cast<size_t>(t[1])] - a;
      const Vector3d e2 = vertices[static_cast<size_t>(t[2])] - a;
      // Moller-Trumbore
      const Vector3d h = d.cross(e2);
      const double det = e1.dot(h);
      const double area2 = e1.cross(e2).norm();
      if (area2 <= 0.0) continue;  // degenerate face: no crossing
      const double f = 1.0 / det;
      if (std::abs(det) <= 1e-12 * area2) {
        // ray parallel to the face plane: grazing only if it lies in that plane
        if (std::abs((p - a).dot(e1.cross(e2))) <= 1e-12 * area2 * scale) return false;
        continue;
      }
      const Vector3d s = p - a;
      const double u = f * s.dot(h);
      if (u < -eps_bary || u > 1.0 + eps_bary) continue;
      const Vector3d qv = s.cross(e1);
      const double v = f * d.dot(qv);
      if (v < -eps_bary || u + v > 1.0 + eps_bary) continue;
      const double tt = f * e2.dot(qv);
      if (tt < -eps_t) continue;
      // near an edge or a vertex, or the point lies on the face: unusable ray
      if (u < eps_bary || v < eps_bary || u + v > 1.0 - eps_bary || tt <= eps_t) return false;
      sum += det > 0.0 ? -1 : 1;  // det > 0: d against the normal (entering)
    }
  }
  *w = sum;
  return true;
}

void MeshDistance::Impl::build_voxels() const {
  // cells of about 1/48 of the largest extent, with one cell of margin all round
  const Vector3d ext = bbox_hi - bbox_lo;
  voxel_h = std::max(ext.maxCoeff() / 48.0, 1e-9);
  voxel_lo = bbox_lo - Vector3d::Constant(voxel_h);
  for (int k = 0; k < 3; ++k) voxel_dims[k] = std::max(1, static_cast<int>(std::ceil(ext[k] / voxel_h)) + 2);
  const size_t nx = static_cast<size_t>(voxel_dims[0]), ny = static_cast<size_t>(voxel_dims[1]),
               nz = static_cast<size_t>(voxel_dims[2]);
  auto id = [&](size_t x, size_t y, size_t z) { return (x * ny + y) * nz + z; };
  constexpr uint8_t kNear = 0, kFree = 3;  // kFree: not touched, not yet labelled
  voxels.assign(nx * ny * nz, kFree);
  // mark the cells that a triangle's bounding box (grown by a small tolerance) overlaps
  const double tol = 1e-9 * scale + 1e-6 * voxel_h;
  for (const Eigen::Vector3i& t : triangles) {
    Vector3d lo = vertices[static_cast<size_t>(t[0])], hi = lo;
    for (int k = 1; k < 3; ++k) {
      lo = lo.cwiseMin(vertices[static_cast<size_t>(t[k])]);
      hi = hi.cwiseMax(vertices[static_cast<size_t>(t[k])]);
    }
    int a[3], b[3];
    for (int k = 0; k < 3; ++k) {
      a[k] = std::clamp(static_cast<int>(std::floor((lo[k] - tol - voxel_lo[k]) / voxel_h)), 0, voxel_dims[k] - 1);
      b[k] = std::clamp(static_cast<int>(std::floor((hi[k] + tol - voxel_lo[k]) / voxel_h)), 0, voxel_dims[k] - 1);
    }
    for (int x = a[0]; x <= b[0]; ++x) {
      for (int y = a[1]; y <= b[1]; ++y) {
        for (int z = a[2]; z <= b[2]; ++z) {
          voxels[id(static_cast<size_t>(x), static_cast<size_t>(y), static_cast<size_t>(z))] = kNear;
        }
      }
    }
  }
  // the untouched cells in face-connected regions: no surface crosses a region (the closed
  // cells do not meet any triangle), so one ray cast from a cell centre labels all of it
  std::vector<size_t> stack;
  for (size_t start = 0; start < voxels.size(); ++start) {
    if (voxels[start] != kFree) continue;
    const size_t sx = start / (ny * nz), sy = (start / nz) % ny, sz = start % nz;
    const Vector3d c = voxel_lo + voxel_h * Vector3d(static_cast<double>(sx) + 0.5, static_cast<double>(sy) + 0.5,
                                                     static_cast<double>(sz) + 0.5);
    int w = 0;
    bool decided = false;
    for (const Vector3d& d : ray_directions()) {
      if (winding(c, d, &w)) {
        decided = true;
        break;
      }
    }
    // a region whose rays all grazed stays "ray cast needed" (label 0)
    const uint8_t label = decided ? (w > 0 ? 2 : 1) : kNear;
    voxels[start] = label;
    stack.assign(1, start);
    while (!stack.empty()) {
      const size_t v = stack.back();
      stack.pop_back();
      const size_t x = v / (ny * nz), y = (v / nz) % ny, z = v % nz;
      auto push = [&](size_t u) {
        if (voxels[u] == kFree) {
          voxels[u] = label;
          stack.push_back(u);
        }
      };
      if (x > 0) push(id(x - 1, y, z));
      if (x + 1 < nx) push(id(x + 1, y, z));
      if (y > 0) push(id(x, y - 1, z));
      if (y + 1 < ny) push(id(x, y + 1, z));
      if (z > 0) push(id(x, y, z - 1));
      if (z + 1 < nz) push(id(x, y, z + 1));
    }
  }
}


namespace {

// one line of the squared Euclidean distance transform (Felzenszwalb & Huttenlocher 2012):
// d[q] = min_p f[p] + (q - p)^2 and the source of the minimising p. f >= kFar means "no
// source". v, z: work arrays of sizes n and n + 1
constexpr double kFar = 1e30;
void edt_line(int n, const double* f, const int32_t* src_in, double* d, int32_t* src_out, int* v, double* z) {
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (f[q] >= kFar) continue;
    const double fq = f[q] + static_cast<double>(q) * q;
    while (k >= 0) {
      const int r = v[k];
      const double s = (fq - (f[r] + static_cast<double>(r) * r)) / (2.0 * (q - r));
      if (s <= z[k]) {
        --k;
      } else {
        ++k;
        v[k] = q;
        z[k] = s;
        z[k + 1] = kFar;
        break;
      }
    }
    if (k < 0) {
      k = 0;
      v[0] = q;
      z[0] = -kFar;
      z[1] = kFar;
    }
  }
  if (k < 0) {
    for (int q = 0; q < n; ++q) {
      d[q] = kFar;
      src_out[q] = -1;
    }
    return;
  }
  int j = 0;
  for (int q = 0; q < n; ++q) {
    while (z[j + 1] < q) ++j;
    const double dq = static_cast<double>(q - v[j]);
    d[q] = dq * dq + f[v[j]];
    src_out[q] = src_in[v[j]];
  }
}

// the float nearest to x that is <= x
float float_down(double x) {
  float f = static_cast<float>(x);
  if (static_cast<double>(f) > x) f = std::nextafter(f, -std::numeric_limits<float>::infinity());
  return f;
}

}  // namespace

MeshDistanceResult MeshDistance::Impl::result(const Vector3d& p, double best2, int tri, const TriangleClosest& c) const {
  MeshDistanceResult r;
  r.distance = std::sqrt(best2);
  r.closest = c.point;
  r.triangle = tri;
  const Eigen::Vector3i& t = triangles[static_cast<size_t>(tri)];
  if (c.feature == 0) {
    r.normal = face_normals[static_cast<size_t>(tri)];
  } else if (c.feature <= 3) {
    r.normal = vertex_normals[static_cast<size_t>(t[c.feature - 1])];
  } else {
    r.normal = edge_normals[static_cast<size_t>(tri)][static_cast<size_t>(c.feature - 4)];
  }
  r.inside = r.distance > 1e-12 * scale && (p - r.closest).dot(r.normal) < 0.0;
  r.signed_distance = r.inside ? -r.distance : r.distance;
  return r;
}

double MeshDistance::Impl::bbox_distance2(const Vector3d& p) const {
  double d2 = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double e = std::max({bbox_lo[k] - p[k], 0.0, p[k] - bbox_hi[k]});
    d2 += e * e;
  }
  return d2;
}

void MeshDistance::Impl::build_grid() const {
  Grid& G = grid;
  // about 2^18 nodes over the bounding box grown by 15 mm (beyond it, the lower bound, the
  // distance to the box, exceeds the capsule radii and contact thresholds of the alignment)
  constexpr double kNodes = 262144.0;
  double margin = 0.015;
  const size_t nt = triangles.size();
  std::vector<Vector3d> tlo(nt), thi(nt);
  for (size_t i = 0; i < nt; ++i) {
    const Eigen::Vector3i& t = triangles[i];
    tlo[i] = vertices[static_cast<size_t>(t[0])].cwiseMin(vertices[static_cast<size_t>(t[1])]).cwiseMin(vertices[static_cast<size_t>(t[2])]);
    thi[i] = vertices[static_cast<size_t>(t[0])].cwiseMax(vertices[static_cast<size_t>(t[1])]).cwiseMax(vertices[static_cast<size_t>(t[2])]);
  }
  const Vector3d box = bbox_hi - bbox_lo;
  double h = std::max(std::cbrt((box + Vector3d::Constant(2.0 * margin)).prod() / kNodes), 1e-9 * scale);
  // coarser for meshes of large triangles: at most 24 triangle tests per node, or 32 per
  // triangle (a triangle smaller than the spacing still tests the ~(1 + sqrt 3)^3 = 20 nodes
  // of its band, whatever the spacing: coarsening cannot lower that, and a fine scan would
  // otherwise end with one node a metre)
  for (int attempt = 0; attempt < 30; ++attempt) {
    const double gg = h * std::sqrt(3.0) / 2.0 * (1.0 + 1e-9);
    double work = 0.0;
    for (size_t i = 0; i < nt; ++i) {
      double w = 1.0;
      for (int k = 0; k < 3; ++k) w *= (thi[i][k] - tlo[i][k] + 2.0 * gg) / h + 1.0;
      work += w;
    }
    if (work <= 24.0 * kNodes || work <= 32.0 * static_cast<double>(nt)) break;
    h *= 1.25;
  }
  // the outer two layers of nodes stay out of the band (the flood fill below relies on it)
  margin = std::max(margin, 3.0 * h);
  const Vector3d lo = bbox_lo - Vector3d::Constant(margin);
  G.h = h;
  G.band = h * std::sqrt(3.0) / 2.0 * (1.0 + 1e-9);
  G.origin = lo;
  for (int k = 0; k < 3; ++k) G.n[k] = std::max(4, static_cast<int>(std::ceil((box[k] + 2.0 * margin) / h)) + 1);
  const int n0 = G.n[0], n1 = G.n[1], n2 = G.n[2];
  const size_t s1 = static_cast<size_t>(n2), s0 = static_cast<size_t>(n1) * s1;  // index strides
  const size_t N = static_cast<size_t>(n0) * s0;
  auto id = [&](int x, int y, int z) { return static_cast<size_t>(x) * s0 + static_cast<size_t>(y) * s1 + static_cast<size_t>(z); };
  auto node = [&](int x, int y, int z) { return Vector3d(lo + h * Vector3d(x, y, z)); };
  const double g = G.band, g2 = g * g;

  // exact distances of the nodes within g of a triangle (the band)
  std::vector<double> best2(N, std::numeric_limits<double>::infinity());
  G.tri.assign(N, -1);
  for (size_t i = 0; i < nt; ++i) {
    int a[3], b[3];
    bool empty = false;
    for (int k = 0; k < 3; ++k) {
      a[k] = std::max(0, static_cast<int>(std::ceil((tlo[i][k] - g - lo[k]) / h)));
      b[k] = std::min(G.n[k] - 1, static_cast<int>(std::floor((thi[i][k] + g - lo[k]) / h)));
      empty = empty || a[k] > b[k];
    }
    if (empty) continue;
    const Eigen::Vector3i& t = triangles[i];
    const Vector3d& va = vertices[static_cast<size_t>(t[0])];
    const Vector3d& vb = vertices[static_cast<size_t>(t[1])];
    const Vector3d& vc = vertices[static_cast<size_t>(t[2])];
    const Vector3d& fn = face_normals[i];
    const bool planar = fn.squaredNorm() > 0.5;
    for (int x = a[0]; x <= b[0]; ++x) {
      for (int y = a[1]; y <= b[1]; ++y) {
        for (int z = a[2]; z <= b[2]; ++z) {
          const Vector3d p = node(x, y, z);
          if (planar && std::abs(fn.dot(p - va)) > g) continue;  // farther than g from the plane
          const TriangleClosest c = closest_on_triangle(p, va, vb, vc);
          const double d2 = (c.point - p).squaredNorm();
          const size_t j = id(x, y, z);
          if (d2 < best2[j]) {
            best2[j] = d2;
            G.tri[j] = static_cast<int32_t>(i);
          }
        }
      }
    }
  }
  std::vector<uint8_t> in_band(N);
  for (size_t j = 0; j < N; ++j) in_band[j] = best2[j] <= g2 ? 1 : 0;

  // the distance transform of the band nodes (squared, in node units) with the nearest band
  // node, one axis at a time
  std::vector<double> f(N);
  std::vector<int32_t> src(N);
  for (size_t j = 0; j < N; ++j) {
    f[j] = in_band[j] ? 0.0 : kFar;
    src[j] = in_band[j] ? static_cast<int32_t>(j) : -1;
  }
  {
    const int nmax = std::max({n0, n1, n2});
    std::vector<double> lf(static_cast<size_t>(nmax)), ld(static_cast<size_t>(nmax)), zb(static_cast<size_t>(nmax) + 1);
    std::vector<int32_t> ls(static_cast<size_t>(nmax)), lso(static_cast<size_t>(nmax));
    std::vector<int> v(static_cast<size_t>(nmax));
    auto line = [&](size_t start, int len, size_t stride) {
      bool any = false;
      for (int q = 0; q < len; ++q) {
        lf[static_cast<size_t>(q)] = f[start + static_cast<size_t>(q) * stride];
        ls[static_cast<size_t>(q)] = src[start + static_cast<size_t>(q) * stride];
        any = any || lf[static_cast<size_t>(q)] < kFar;
      }
      if (!any) return;
      edt_line(len, lf.data(), ls.data(), ld.data(), lso.data(), v.data(), zb.data());
      for (int q = 0; q < len; ++q) {
        f[start + static_cast<size_t>(q) * stride] = ld[static_cast<size_t>(q)];
        src[start + static_cast<size_t>(q) * stride] = lso[static_cast<size_t>(q)];
      }
    };
    for (int x = 0; x < n0; ++x) {
      for (int y = 0; y < n1; ++y) line(id(x, y, 0), n2, 1);
    }
    for (int x = 0; x < n0; ++x) {
      for (int z = 0; z < n2; ++z) line(id(x, 0, z), n1, s1);
    }
    for (int y = 0; y < n1; ++y) {
      for (int z = 0; z < n2; ++z) line(id(0, y, z), n0, s0);
    }
  }
  // lower bounds: exact in the band, max(g, dist(band) - g) elsewhere; the triangle of the
  // nearest band node as the candidate
  G.lower.assign(N, 0.0f);
  for (size_t j = 0; j < N; ++j) {
    if (in_band[j]) {
      G.lower[j] = float_down(std::sqrt(best2[j]));
    } else if (src[j] >= 0) {
      G.lower[j] = float_down(std::max(g, std::sqrt(f[j]) * h - g));
      G.tri[j] = G.tri[static_cast<size_t>(src[j])];
    } else {
      G.lower[j] = float_down(g);  // no band node at all (not for a mesh inside the grid)
    }
  }
  // the side of the non-band nodes, one inside() test per face-connected region. the outer
  // layer is outside (beyond the bounding box); every other node has all six neighbours, and
  // the flood fill never enters the outer layer, which is labelled first
  G.side.assign(N, 0);
  if (!is_closed) return;
  for (int x = 0; x < n0; ++x) {
    for (int y = 0; y < n1; ++y) {
      for (int z = 0; z < n2; ++z) {
        if (x == 0 || y == 0 || z == 0 || x == n0 - 1 || y == n1 - 1 || z == n2 - 1) G.side[id(x, y, z)] = 1;
      }
    }
  }
  const std::array<ptrdiff_t, 6> step = {1, -1, static_cast<ptrdiff_t>(s1), -static_cast<ptrdiff_t>(s1),
                                         static_cast<ptrdiff_t>(s0), -static_cast<ptrdiff_t>(s0)};
  std::vector<size_t> stack;
  for (int sx = 1; sx < n0 - 1; ++sx) {
    for (int sy = 1; sy < n1 - 1; ++sy) {
      for (int sz = 1; sz < n2 - 1; ++sz) {
        const size_t start = id(sx, sy, sz);
        if (G.side[start] != 0 || in_band[start]) continue;
        const int8_t label = inside_of(node(sx, sy, sz)) ? -1 : 1;
        G.side[start] = label;
        stack.assign(1, start);
        while (!stack.empty()) {
          const size_t u = stack.back();
          stack.pop_back();
          for (const ptrdiff_t d : step) {
            const size_t w = static_cast<size_t>(static_cast<ptrdiff_t>(u) + d);
            if (G.side[w] == 0 && !in_band[w]) {
              G.side[w] = label;
              stack.push_back(w);
            }
          }
        }
      }
    }
  }
}

bool MeshDistance::Impl::grid_corners(const Vector3d& p, Corners* c) const {
  const Grid& G = grid;
  int b[3];
  double u[3];
  for (int k = 0; k < 3; ++k) {
    const double t = (p[k] - G.origin[k]) / G.h;
    if (!(t >= 0.0 && t <= static_cast<double>(G.n[k] - 1))) return false;
    b[k] = std::min(static_cast<int>(t), G.n[k] - 2);
    u[k] = p[k] - (G.origin[k] + G.h * b[k]);  // offset from the lowest corner, in [0, h]
  }
  const size_t s1 = static_cast<size_t>(G.n[2]), s0 = static_cast<size_t>(G.n[1]) * s1;
  const size_t base = static_cast<size_t>(b[0]) * s0 + static_cast<size_t>(b[1]) * s1 + static_cast<size_t>(b[2]);
  // squared distances to the corners in one array (the square roots vectorise)
  const double h = G.h;
  const double x2[2] = {u[0] * u[0], (u[0] - h) * (u[0] - h)}, y2[2] = {u[1] * u[1], (u[1] - h) * (u[1] - h)},
               z2[2] = {u[2] * u[2], (u[2] - h) * (u[2] - h)};
  Eigen::Array<double, 8, 1> r2;
  for (int i = 0; i < 8; ++i) {
    const int dx = i >> 2, dy = (i >> 1) & 1, dz = i & 1;
    r2[i] = x2[dx] + y2[dy] + z2[dz];
    c->j[i] = base + static_cast<size_t>(dx) * s0 + static_cast<size_t>(dy) * s1 + static_cast<size_t>(dz);
  }
  Eigen::Map<Eigen::Array<double, 8, 1>>(c->r) = r2.sqrt();
  return true;
}

double MeshDistance::Impl::candidate_closest(const Vector3d& p, const Corners& c, int* best_tri, TriangleClosest* best) const {
  int seen[8];
  int ns = 0;
  double best2 = std::numeric_limits<double>::infinity();
  *best_tri = -1;
  for (int i = 0; i < 8; ++i) {
    const int ti = grid.tri[c.j[i]];
    if (ti < 0 || std::find(seen, seen + ns, ti) != seen + ns) continue;
    seen[ns++] = ti;
    const Eigen::Vector3i& t = triangles[static_cast<size_t>(ti)];
    const TriangleClosest tc = closest_on_triangle(p, vertices[static_cast<size_t>(t[0])], vertices[static_cast<size_t>(t[1])],
                                                   vertices[static_cast<size_t>(t[2])]);
    const double d2 = (tc.point - p).squaredNorm();
    if (d2 < best2) {
      best2 = d2;
      *best_tri = ti;
      *best = tc;
    }
  }
  return best2;
}

MeshDistance::MeshDistance(const TriangleMesh& mesh) : impl_(std::make_unique<Impl>()) {
  if (mesh.vertices.empty() || mesh.triangles.empty()) {
    throw InputError("mesh '" + mesh.name + "': cannot build a distance query for an empty mesh (" +
                     std::to_string(mesh.vertices.size()) + " vertices, " +
                     std::to_string(mesh.triangles.size()) + " triangles)");
  }
  Impl& m = *impl_;
  m.vertices = mesh.vertices;
  m.triangles = mesh.triangles;
  const int nv = static_cast<int>(m.vertices.size());
  for (size_t i = 0; i < m.vertices.size(); ++i) {
    if (!m.vertices[i].allFinite()) {
      throw InputError("mesh '" + mesh.name + "': vertex " + std::to_string(i) + " is not finite");
    }
  }
  for (size_t i = 0; i < m.triangles.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      if (m.triangles[i][k] < 0 || m.triangles[i][k] >= nv) {
        throw InputError("mesh '" + mesh.name + "': triangle " + std::to_string(i) +
                         " has vertex index " + std::to_string(m.triangles[i][k]) + " out of range [0, " +
                         std::to_string(nv) + ")");
      }
    }
  }
  const MeshProperties props = mesh_properties(mesh);
  m.is_closed = props.closed;
  m.scale = std::max((props.bbox_max - props.bbox_min).norm(), 1e-300);
  m.bbox_lo = props.bbox_min;
  m.bbox_hi = props.bbox_max;

  // pseudo-normals by vertex index
  const size_t nt = m.triangles.size();
  m.face_normals.assign(nt, Vector3d::Zero());
  m.vertex_normals.assign(m.vertices.size(), Vector3d::Zero());
  m.edge_normals.assign(nt, {Vector3d::Zero(), Vector3d::Zero(), Vector3d::Zero()});
  std::unordered_map<uint64_t, Vector3d> edge_sum;
  edge_sum.reserve(nt * 2);
  for (size_t i = 0; i < nt; ++i) {
    const Eigen::Vector3i& t = m.triangles[i];
    const Vector3d& a = m.vertices[static_cast<size_t>(t[0])];
    const Vector3d& b = m.vertices[static_cast<size_t>(t[1])];
    const Vector3d& c = m.vertices[static_cast<size_t>(t[2])];
    const Vector3d cr = (b - a).cross(c - a);
    const double len = cr.norm();
    if (len > 0.0) m.face_normals[i] = cr / len;
    const Vector3d& fn = m.face_normals[i];
    for (int k = 0; k < 3; ++k) {
      const Vector3d& v0 = m.vertices[static_cast<size_t>(t[k])];
      const Vector3d e1 = m.vertices[static_cast<size_t>(t[(k + 1) % 3])] - v0;
      const Vector3d e2 = m.vertices[static_cast<size_t>(t[(k + 2) % 3])] - v0;
      const double n1 = e1.norm(), n2 = e2.norm();
      if (n1 > 0.0 && n2 > 0.0) {
        const double angle = std::acos(std::clamp(e1.dot(e2) / (n1 * n2), -1.0, 1.0));
        m.vertex_normals[static_cast<size_t>(t[k])] += angle * fn;
      }
      // (operator[] would default-construct an Eigen vector, which leaves it uninitialised)
      edge_sum.try_emplace(edge_key(t[k], t[(k + 1) % 3]), Vector3d::Zero()).first->second += fn;
    }
  }
  for (auto& v : m.vertex_normals) {
    const double len = v.norm();
    v = len > 0.0 ? Vector3d(v / len) : Vector3d::UnitZ();
  }
  for (size_t i = 0; i < nt; ++i) {
    const Eigen::Vector3i& t = m.triangles[i];
    for (int k = 0; k < 3; ++k) {
      const Vector3d e = edge_sum.at(edge_key(t[k], t[(k + 1) % 3]));
      const double len = e.norm();
      m.edge_normals[i][static_cast<size_t>(k)] = len > 0.0 ? Vector3d(e / len) : m.face_normals[i];
    }
  }

  // the tree
  std::vector<Vector3d> centroids(nt);
  for (size_t i = 0; i < nt; ++i) {
    const Eigen::Vector3i& t = m.triangles[i];
    centroids[i] = (m.vertices[static_cast<size_t>(t[0])] + m.vertices[static_cast<size_t>(t[1])] +
                    m.vertices[static_cast<size_t>(t[2])]) / 3.0;
  }
  m.order.resize(nt);
  std::iota(m.order.begin(), m.order.end(), 0);
  m.nodes.reserve(2 * nt / 2 + 2);
  m.nodes.emplace_back();
  m.build(0, 0, static_cast<int>(nt), centroids);
}

std::shared_ptr<const MeshDistance> shared_mesh_distance(const TriangleMesh& mesh) {
  return mesh_cached<const MeshDistance>(
      mesh, [](const TriangleMesh& m) { return std::make_shared<const MeshDistance>(m); });
}

std::future<std::shared_ptr<const MeshDistance>> shared_mesh_distance_async(const TriangleMesh& mesh) {
  return std::async(std::launch::async, [&mesh] {
    std::shared_ptr<const MeshDistance> d = shared_mesh_distance(mesh);
    d->prepare();
    return d;
  });
}

MeshDistance::~MeshDistance() = default;
MeshDistance::MeshDistance(MeshDistance&&) noexcept = default;
MeshDistance& MeshDistance::operator=(MeshDistance&&) noexcept = default;

bool MeshDistance::closed() const { return impl_->is_closed; }
const std::vector<Vector3d>& MeshDistance::vertices() const { return impl_->vertices; }
const std::vector<Eigen::Vector3i>& MeshDistance::triangles() const { return impl_->triangles; }

void MeshDistance::triangles_in_box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, std::vector<int>* out) const {
  const Impl& m = *impl_;
  if (m.nodes.empty()) return;
  auto meets = [&](const Vector3d& a, const Vector3d& b) {
    return (a.array() <= hi.array()).all() && (b.array() >= lo.array()).all();
  };
  std::vector<int> stack{0};
  while (!stack.empty()) {
    const Node& n = m.nodes[static_cast<size_t>(stack.back())];
    stack.pop_back();
    if (!meets(n.lo, n.hi)) continue;
    if (n.count > 0) {
      for (int i = n.first; i < n.first + n.count; ++i) {
        const int t = m.order[static_cast<size_t>(i)];
        const Eigen::Vector3i& f = m.triangles[static_cast<size_t>(t)];
        const Vector3d &a = m.vertices[static_cast<size_t>(f[0])], &b = m.vertices[static_cast<size_t>(f[1])],
                       &c = m.vertices[static_cast<size_t>(f[2])];
        if (meets(a.cwiseMin(b).cwiseMin(c), a.cwiseMax(b).cwiseMax(c))) out->push_back(t);
      }
    } else {
      stack.push_back(n.first);
      stack.push_back(n.first + 1);
    }
  }
}

double MeshDistance::distance(const Eigen::Vector3d& p, double upper_bound) const {
  double best2 = 0.0;
  int tri = -1;
  TriangleClosest c;
  const double b = std::min(upper_bound, 1e150);
  impl_->closest(p, b * b * (1.0 + 1e-12) + 1e-300, &best2, &tri, &c);
  if (tri < 0) return std::nextafter(b, std::numeric_limits<double>::infinity());
  return std::sqrt(best2);
}

bool MeshDistance::inside(const Eigen::Vector3d& p) const { return impl_->inside_of(p); }

bool MeshDistance::Impl::inside_of(const Vector3d& p) const {
  const Impl& m = *this;
  if (!m.is_closed) return false;
  // outside the bounding box: outside
  for (int k = 0; k < 3; ++k) {
    if (!(p[k] >= m.bbox_lo[k] && p[k] <= m.bbox_hi[k])) return false;
  }
  std::call_once(m.voxels_once, [&m] { m.build_voxels(); });
  int c[3];
  for (int k = 0; k < 3; ++k) {
    c[k] = std::clamp(static_cast<int>(std::floor((p[k] - m.voxel_lo[k]) / m.voxel_h)), 0, m.voxel_dims[k] - 1);
  }
  const uint8_t label = m.voxels[(static_cast<size_t>(c[0]) * static_cast<size_t>(m.voxel_dims[1]) +
                                  static_cast<size_t>(c[1])) * static_cast<size_t>(m.voxel_dims[2]) +
                                 static_cast<size_t>(c[2])];
  if (label == 1) return false;
  if (label == 2) return true;
  const auto& dirs = ray_directions();
  for (const Vector3d& d : dirs) {
    int w = 0;
    if (m.winding(p, d, &w)) return w > 0;
  }
  // every ray grazed: vote by the pseudo-normal of the closest feature
  double best2 = 0.0;
  int tri = -1;
  TriangleClosest tc;
  m.closest(p, std::numeric_limits<double>::infinity(), &best2, &tri, &tc);
  return tri >= 0 && m.result(p, best2, tri, tc).inside;
}

MeshDistanceResult MeshDistance::closest_point(const Eigen::Vector3d& p, double upper_bound) const {
  const Impl& m = *impl_;
  double best2 = 0.0;
  int tri = -1;
  TriangleClosest c;
  if (upper_bound < 1e150) {
    m.closest(p, upper_bound * upper_bound * (1.0 + 1e-12) + 1e-300, &best2, &tri, &c);
    if (tri < 0) {
      MeshDistanceResult r;
      r.distance = r.signed_distance = std::nextafter(upper_bound, std::numeric_limits<double>::infinity());
      r.triangle = -1;
      return r;
    }
  } else {
    m.closest(p, std::numeric_limits<double>::infinity(), &best2, &tri, &c);
  }
  GS_CHECK(tri >= 0);
  return m.result(p, best2, tri, c);
}

// rounding of the stored bounds is outward already; this covers the rounding of the
// Lipschitz sums below
constexpr double kBoundSlack = kGridSlack;

DistanceBounds MeshDistance::distance_bounds(const Eigen::Vector3d& p, bool quick) const {
  const Impl& m = *impl_;
  const Impl::Grid& G = m.get_grid();
  DistanceBounds b;
  Impl::Corners c;
  if (!m.grid_corners(p, &c)) {
    b.lower = std::max(0.0, std::sqrt(m.bbox_distance2(p)) - kBoundSlack);
    return b;
  }
  double lo = 0.0;
  for (int i = 0; i < 8; ++i) lo = std::max(lo, static_cast<double>(G.lower[c.j[i]]) - c.r[i]);
  b.lower = std::max(0.0, lo - kBoundSlack);
  if (!quick) {
    int tri = -1;
    TriangleClosest tc;
    const double d2 = m.candidate_closest(p, c, &tri, &tc);
    if (tri >= 0) b.upper = std::sqrt(d2) + kBoundSlack;
  }
  return b;
}

DistanceBounds MeshDistance::signed_distance_bounds(const Eigen::Vector3d& p, bool quick) const {
  const Impl& m = *impl_;
  const Impl::Grid& G = m.get_grid();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  DistanceBounds b;
  b.lower = -kInf;
  Impl::Corners c;
  if (!m.grid_corners(p, &c)) {
    // outside the grid is outside the bounding box, so outside a closed mesh
    if (m.is_closed) b.lower = std::max(0.0, std::sqrt(m.bbox_distance2(p)) - kBoundSlack);
    return b;
  }
  // an outside corner c: sd(p) >= lower(c) - r; an inside one: sd(p) <= -lower(c) + r
  double lo = -kInf, hi = kInf;
  for (int i = 0; i < 8; ++i) {
    const int8_t side = G.side[c.j[i]];
    if (side > 0) {
      lo = std::max(lo, static_cast<double>(G.lower[c.j[i]]) - c.r[i]);
    } else if (side < 0) {
      hi = std::min(hi, -static_cast<double>(G.lower[c.j[i]]) + c.r[i]);
    }
  }
  if (!quick) {
    // |sd(p)| <= the distance to any triangle
    int tri = -1;
    TriangleClosest tc;
    const double d2 = m.candidate_closest(p, c, &tri, &tc);
    if (tri >= 0) {
      const double u = std::sqrt(d2);
      lo = std::max(lo, -u);
      hi = std::min(hi, u);
    }
  }
  b.lower = lo - kBoundSlack;
  b.upper = hi + kBoundSlack;
  return b;
}

// the corners of p's cell that prove a lower bound: true when some corner c (side > 0 if
// outside_only) has lower(c) - |p - c| > value (>= value when inclusive). no square roots
bool MeshDistance::Impl::grid_proves_above(const Vector3d& p, double value, bool outside_only, bool inclusive) const {
  const Grid& G = get_grid();
  int b[3];
  double u[3];
  for (int k = 0; k < 3; ++k) {
    const double t = (p[k] - G.origin[k]) / G.h;
    if (!(t >= 0.0 && t <= static_cast<double>(G.n[k] - 1))) {
      // outside the grid, so outside the bounding box (and outside a closed mesh)
      if (outside_only && !is_closed) return false;
      const double d = std::sqrt(bbox_distance2(p)) - kGridSlack;
      return inclusive ? d >= value : d > value;
    }
    b[k] = std::min(static_cast<int>(t), G.n[k] - 2);
    u[k] = p[k] - (G.origin[k] + G.h * b[k]);
  }
  const size_t s1 = static_cast<size_t>(G.n[2]), s0 = static_cast<size_t>(G.n[1]) * s1;
  const size_t base = static_cast<size_t>(b[0]) * s0 + static_cast<size_t>(b[1]) * s1 + static_cast<size_t>(b[2]);
  const double h = G.h;
  const double x2[2] = {u[0] * u[0], (u[0] - h) * (u[0] - h)}, y2[2] = {u[1] * u[1], (u[1] - h) * (u[1] - h)},
               z2[2] = {u[2] * u[2], (u[2] - h) * (u[2] - h)};
  for (int i = 0; i < 8; ++i) {
    const int dx = i >> 2, dy = (i >> 1) & 1, dz = i & 1;
    const size_t j = base + static_cast<size_t>(dx) * s0 + static_cast<size_t>(dy) * s1 + static_cast<size_t>(dz);
    if (outside_only && G.side[j] <= 0) continue;
    const double e = static_cast<double>(G.lower[j]) - kGridSlack - value;  // lower(c) - value
    if (e < 0.0 || (!inclusive && e == 0.0)) continue;
    const double r2 = x2[dx] + y2[dy] + z2[dz];
    if (inclusive ? e * e >= r2 : e * e > r2) return true;
  }
  return false;
}

bool MeshDistance::distance_exceeds(const Eigen::Vector3d& p, double value) const {
  return impl_->grid_proves_above(p, value, false, false);
}

bool MeshDistance::signed_distance_at_least(const Eigen::Vector3d& p, double value) const {
  // (value <= 0: proven through sd >= 0 only, a sufficient condition)
  return impl_->grid_proves_above(p, std::max(value, 0.0), true, true);
}

MeshDistanceResult MeshDistance::approximate_closest_point(const Eigen::Vector3d& p, bool quick) const {
  const Impl& m = *impl_;
  const Impl::Grid& G = m.get_grid();
  int tri = -1;
  TriangleClosest tc;
  double d2 = std::numeric_limits<double>::infinity();
  Impl::Corners c;
  if (quick || !m.grid_corners(p, &c)) {
    // the triangle of the nearest node (of the grid's boundary node nearest to p outside it)
    tri = G.tri[m.nearest_node(p)];
    if (tri >= 0) {
      const Eigen::Vector3i& t = m.triangles[static_cast<size_t>(tri)];
      tc = closest_on_triangle(p, m.vertices[static_cast<size_t>(t[0])], m.vertices[static_cast<size_t>(t[1])],
                               m.vertices[static_cast<size_t>(t[2])]);
      d2 = (tc.point - p).squaredNorm();
    }
  } else {
    d2 = m.candidate_closest(p, c, &tri, &tc);
  }
  if (tri < 0) return closest_point(p);
  return m.result(p, d2, tri, tc);
}

double MeshDistance::approximate_signed_distance(const Eigen::Vector3d& p, Eigen::Vector3d* normal) const {
  const Impl& m = *impl_;
  const Impl::Grid& G = m.get_grid();
  const int ti = G.tri[m.nearest_node(p)];
  if (ti < 0) {
    const MeshDistanceResult r = closest_point(p);
    if (normal != nullptr) *normal = r.normal;
    return r.signed_distance;
  }
  const Eigen::Vector3i& t = m.triangles[static_cast<size_t>(ti)];
  const TriangleClosest c = closest_on_triangle(p, m.vertices[static_cast<size_t>(t[0])], m.vertices[static_cast<size_t>(t[1])],
                                                m.vertices[static_cast<size_t>(t[2])]);
  const Vector3d e = p - c.point;
  const Vector3d& n = c.feature == 0 ? m.face_normals[static_cast<size_t>(ti)]
                      : c.feature <= 3 ? m.vertex_normals[static_cast<size_t>(t[c.feature - 1])]
                                       : m.edge_normals[static_cast<size_t>(ti)][static_cast<size_t>(c.feature - 4)];
  if (normal != nullptr) *normal = n;
  const double d = e.norm();
  return d > 1e-12 * m.scale && e.dot(n) < 0.0 ? -d : d;
}

double MeshDistance::grid_spacing() const { return impl_->get_grid().h; }

void MeshDistance::prepare() const {
  impl_->get_grid();
  if (impl_->is_closed) std::call_once(impl_->voxels_once, [this] { impl_->build_voxels(); });
}

MeshDistanceResult MeshDistance::query(const Eigen::Vector3d& p) const {
  MeshDistanceResult r = closest_point(p);
  r.inside = impl_->is_closed && r.distance > 1e-12 * impl_->scale && inside(p);
  r.signed_distance = r.inside ? -r.distance : r.distance;
  return r;
}

}  // namespace gs
