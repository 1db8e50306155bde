// Distance from points to a triangle mesh: closest point, unsigned and signed distance
// (negative inside a closed mesh), through a bounding-volume tree built once per mesh.
#pragma once

#include <graspsim/planner/mesh.h>

#include <Eigen/Core>

#include <future>
#include <limits>
#include <memory>
#include <vector>

namespace gs {

struct MeshDistanceResult {
  double distance = 0.0;         // |p - closest|, m
  double signed_distance = 0.0;  // -distance when p is inside (closed meshes), else distance
  bool inside = false;           // meaningful for closed meshes only
  Eigen::Vector3d closest = Eigen::Vector3d::Zero();  // closest point on the surface
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // outward (pseudo-)normal at closest
  int triangle = -1;
};

// an interval that contains a distance: lower <= d <= upper (m)
struct DistanceBounds {
  double lower = 0.0;
  double upper = std::numeric_limits<double>::infinity();
};

// built once per mesh (the mesh is copied); queries are const and thread-safe.
class MeshDistance {
 public:
  explicit MeshDistance(const TriangleMesh& mesh);
  ~MeshDistance();
  MeshDistance(MeshDistance&&) noexcept;
  MeshDistance& operator=(MeshDistance&&) noexcept;

  // closest point, distance and (closed meshes) the inside flag of p (m, in the mesh frame)
  MeshDistanceResult query(const Eigen::Vector3d& p) const;
  // true when the mesh has no boundary edge (by vertex index); inside tests need it
  bool closed() const;
  // the mesh's vertices (m, the mesh frame) and triangles, as copied at construction
  const std::vector<Eigen::Vector3d>& vertices() const;
  const std::vector<Eigen::Vector3i>& triangles() const;
  // the triangles (indices into triangles()) whose bounding boxes meet the box [lo, hi] (the
  // mesh frame), through the bounding-volume tree, appended to out in no fixed order
  void triangles_in_box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, std::vector<int>* out) const;
  // unsigned distance only (no inside test, faster). the search stops once the distance is
  // known to exceed upper_bound: then some value > upper_bound is returned.
  double distance(const Eigen::Vector3d& p, double upper_bound = 1e300) const;
  // like query() but without the ray cast: inside and signed_distance come from the side of
  // the closest feature's pseudo-normal (exact for a closed manifold mesh; it can err at
  // pinch vertices and on open meshes, where query() has no inside test at all). for the
  // many near-surface queries of the alignment (refinement, press depth).
  // with upper_bound: the search stops once the distance is known to exceed it, and then the
  // result has triangle = -1 and a distance > upper_bound (the other fields unset)
  MeshDistanceResult closest_point(const Eigen::Vector3d& p, double upper_bound = 1e300) const;
  // winding-number inside test (signed ray crossings, robust to pinch vertices and
  // overlapping closed parts); always false for open meshes. the first call builds a voxel
  // classification of the bounding box (cells that no triangle's box touches, labelled inside
  // or outside by one ray cast per connected region), so later points in such a cell are
  // answered without a ray cast; the answer is the same.
  bool inside(const Eigen::Vector3d& p) const;

  // O(1) queries through a distance grid built on the first call of any of them (about 2^18
  // nodes over the bounding box grown by 15 mm; some tens of ms for a 16k-triangle scan), for
  // the many tests of the alignment that only need to know on which side of a threshold a
  // distance lies. the bounds are rigorous, never estimates (1-Lipschitz bounds from exact
  // distances at the nodes near the surface and exact Euclidean distances to those nodes
  // elsewhere, rounded outward; the upper bounds are exact distances to candidate triangles);
  // they are tight to about one grid spacing.
  // bounds on distance(p). quick: the lower bound only (upper = inf), no triangle test.
  // outside the grid: lower = the distance to the bounding box, upper = inf
  DistanceBounds distance_bounds(const Eigen::Vector3d& p, bool quick = false) const;
  // bounds on the signed distance (negative inside; the side by the winding number, as
  // inside()). where the side is unknown (open meshes; within about a grid spacing of the
  // surface) a bound is -inf or inf in quick mode and -/+ the upper distance bound otherwise
  DistanceBounds signed_distance_bounds(const Eigen::Vector3d& p, bool quick = false) const;
  // true when the grid proves distance(p) > value (cheaper than distance_bounds: no triangle
  // test, no square root, the first corner of p's cell that proves it ends the test); false
  // when it does not (the distance can still be above value)
  bool distance_exceeds(const Eigen::Vector3d& p, double value) const;
  // true when the grid proves that p is outside with signed distance >= value (as
  // distance_exceeds; value <= 0 is tested as 0; always false for open meshes)
  bool signed_distance_at_least(const Eigen::Vector3d& p, double value) const;
  // the closest point to p on a few candidate triangles (those of the grid nodes around p):
  // a point on the surface with its pseudo-normal; its distance is an upper bound of
  // distance(p) and usually equal to it near the surface (inside/signed_distance as
  // closest_point()). quick, and outside the grid: the triangle of the nearest node only (a few
  // times faster, a coarser point; outside the grid the node nearest to p on its boundary)
  MeshDistanceResult approximate_closest_point(const Eigen::Vector3d& p, bool quick = false) const;
  // approximate_closest_point(p, true) in short: the signed distance to that point (side of
  // its pseudo-normal) and the pseudo-normal (normal may be null)
  double approximate_signed_distance(const Eigen::Vector3d& p, Eigen::Vector3d* normal) const;
  // the grid spacing (m); builds the grid if needed
  double grid_spacing() const;
  // builds the lazily built structures (the grid, and the voxel classification of a closed
  // mesh) now: before the queries that need them, on another thread or before forking
  // processes that would each build their own. Thread-safe; the answers do not change.
  void prepare() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// the distance structure of mesh from a process-wide cache of the last 4 meshes asked for, by
// content (the same vertices and triangles; the name does not matter), built on a miss. The
// stages of a plan each need the object's (the fingertip refinement, the closing, the hold
// test), and so do the copies of the mesh that worlds keep; one build and one lazily built
// grid and voxel classification serve them all. Thread-safe.
// @throws InputError as the constructor
std::shared_ptr<const MeshDistance> shared_mesh_distance(const TriangleMesh& mesh);

// shared_mesh_distance(mesh), prepared (MeshDistance::prepare), on a thread of its own: other
// work overlaps the build, and get() returns it (or rethrows the build's InputError). mesh must
// stay alive until then.
std::future<std::shared_ptr<const MeshDistance>> shared_mesh_distance_async(const TriangleMesh& mesh);

}  // namespace gs
