// Distance from points to a triangle mesh: closest point, unsigned and signed distance
// (negative inside a closed mesh), through a bounding-volume tree built once per mesh.
#pragma once

#include <graspsim/planner/mesh.h>

#include <Eigen/Core>

#include <memory>

namespace gs {

struct MeshDistanceResult {
  double distance = 0.0;         // |p - closest|, m
  double signed_distance = 0.0;  // -distance when p is inside (closed meshes), else distance
  bool inside = false;           // meaningful for closed meshes only
  Eigen::Vector3d closest = Eigen::Vector3d::Zero();  // closest point on the surface
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // outward (pseudo-)normal at closest
  int triangle = -1;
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
  // unsigned distance only (no inside test, faster). the search stops once the distance is
  // known to exceed upper_bound: then some value > upper_bound is returned.
  double distance(const Eigen::Vector3d& p, double upper_bound = 1e300) const;
  // winding-number inside test (signed ray crossings, robust to pinch vertices and
  // overlapping closed parts); always false for open meshes
  bool inside(const Eigen::Vector3d& p) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gs
