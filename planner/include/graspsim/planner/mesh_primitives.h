// Closed triangle meshes of primitive shapes (box, sphere, cylinder, capsule) for tests,
// demos and simple objects. All are centred at the origin, long axis z, outward normals
// (counter-clockwise seen from outside), no duplicate vertices: every mesh is closed and
// manifold by index (mesh_properties().closed, no non-manifold edges).
#pragma once

#include <graspsim/planner/mesh.h>

#include <Eigen/Core>

#include <string>

namespace gs {

// box with full side lengths size (m, each finite > 0): 8 vertices, 12 triangles.
// Throws InputError for a bad size.
TriangleMesh make_box(const Eigen::Vector3d& size, const std::string& name = "box");

// icosphere of the given radius (m, finite > 0): a regular icosahedron subdivided
// subdivisions times (0..7), vertices on the sphere, 20 * 4^subdivisions triangles.
// The polyhedron is inscribed, so its volume is slightly below 4/3 pi r^3.
TriangleMesh make_sphere(double radius, int subdivisions = 3, const std::string& name = "sphere");

// capped cylinder, axis z from -height/2 to +height/2 (m, finite > 0), a regular
// segments-gon (3..4096) cross-section inscribed in the circle of radius r; caps are fans
// around a centre vertex: 2 * segments + 2 vertices, 4 * segments triangles.
TriangleMesh make_cylinder(double radius, double height, int segments = 32,
                           const std::string& name = "cylinder");

// capsule: a cylinder of the given radius whose axis segment runs along z from -length/2 to
// +length/2 (length >= 0, finite; total height length + 2 radius), closed by two hemispheres
// with rings (1..1024) latitude rings each between pole and equator and segments (3..4096)
// points per ring. Vertices lie on the ideal surface.
TriangleMesh make_capsule(double radius, double length, int segments = 32, int rings = 8,
                          const std::string& name = "capsule");

}  // namespace gs
