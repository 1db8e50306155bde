// Geometric properties of a triangle mesh: closedness, volume, centroids, extent.
#pragma once

#include <memory>

#include <graspsim/planner/mesh.h>

#include <Eigen/Core>

namespace gs {

// Edges are counted by vertex index (undirected), never by position: two distinct vertices at
// the same position (a "pinch pair" in a scan) are different vertices. Edges of a triangle that
// repeats an index (i, i) are skipped.
struct MeshProperties {
  int num_vertices = 0;
  int num_triangles = 0;
  int boundary_edges = 0;      // edges used by exactly one triangle (after welding by index)
  int nonmanifold_edges = 0;   // edges used by more than two triangles
  int misoriented_edges = 0;   // edges used by two triangles that traverse it in the same
                               // direction (inconsistent winding: one of the normals is flipped)
  bool closed = false;         // boundary_edges == 0 (and at least one triangle)
  double area = 0.0;           // m^2
  double signed_volume = 0.0;  // m^3, positive for outward normals (meaningful when closed)
  Eigen::Vector3d area_centroid = Eigen::Vector3d::Zero();    // m, area-weighted centre of the
                                                              // surface (vertex mean if area 0)
  // m, centre of the enclosed solid (uniform density) when volume_centroid_valid; otherwise
  // (open mesh, or |signed_volume| negligible) it is set equal to area_centroid.
  Eigen::Vector3d volume_centroid = Eigen::Vector3d::Zero();
  bool volume_centroid_valid = false;  // closed and |signed_volume| > 1e-12 * max_extent^3
  Eigen::Vector3d bbox_min = Eigen::Vector3d::Zero();  // m, over all vertices (zero if none)
  Eigen::Vector3d bbox_max = Eigen::Vector3d::Zero();
  double max_extent = 0.0;     // largest bbox side, m
};

// Computes the properties above in O(V + F). Precondition: every triangle index is in
// [0, vertices.size()) (GS_CHECK). The volume is summed relative to the bbox centre, so the
// result does not lose precision when the mesh sits far from the origin.
MeshProperties mesh_properties(const TriangleMesh& mesh);

// the same from the process-wide cache by mesh content (mesh_cache.h): for the many worlds of
// one hold test, which each add the same object
std::shared_ptr<const MeshProperties> shared_mesh_properties(const TriangleMesh& mesh);

}  // namespace gs
