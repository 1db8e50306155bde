// A triangle mesh: the object representation shared by every stage.
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

namespace gs {

// vertices in metres (after any scale option), triangles as vertex indices in
// counter-clockwise order seen from outside (outward normals by the right-hand rule).
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;
  std::string name;  // file stem or a given name, used in messages
};

}  // namespace gs
