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

  MeshDistanceResult query(const Eigen::Vector3d& p) const;
  bool closed() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gs
