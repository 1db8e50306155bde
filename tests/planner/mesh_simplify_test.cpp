// simplify_mesh (planner/mesh_simplify.h): a fine closed mesh comes down to the budget with its
// shape (every input vertex within the error bound of the simplified surface, the volume, a
// closed surface), a mesh within the budget is returned as it is, a triangle soup is welded
// first, bad options are InputErrors
#include <graspsim/planner/error.h>
#include <graspsim/planner/mesh_distance.h>
#include <graspsim/planner/mesh_primitives.h>
#include <graspsim/planner/mesh_properties.h>
#include <graspsim/planner/mesh_simplify.h>

#include <gtest/gtest.h>

#include <cmath>

namespace gs {
namespace {

TEST(MeshSimplify, AFineSphereKeepsItsShapeWithinTheBound) {
  const TriangleMesh fine = make_sphere(0.03, 7);  // 327,680 triangles
  ASSERT_GT(fine.triangles.size(), 300000u);
  SimplifyOptions o;
  const SimplifyResult r = simplify_mesh(fine, o);
  ASSERT_TRUE(r.simplified);
  EXPECT_EQ(r.triangles_before, static_cast<int>(fine.triangles.size()));
  EXPECT_LE(static_cast<int>(r.mesh.triangles.size()), o.max_triangles);
  EXPECT_GT(r.mesh.triangles.size(), 1000u);
  EXPECT_LE(r.error, o.max_error);
  const MeshProperties before = mesh_properties(fine), after = mesh_properties(r.mesh);
  EXPECT_TRUE(after.closed);
  EXPECT_NEAR(after.signed_volume, before.signed_volume, 1e-3 * before.signed_volume);
  // every input vertex within the bound of the simplified surface (meshoptimizer's error is an
  // estimate: twice the bound is the test's margin), and the kept vertices are input vertices
  const MeshDistance md(r.mesh);
  double worst = 0.0;
  for (size_t i = 0; i < fine.vertices.size(); i += 7) worst = std::max(worst, md.query(fine.vertices[i]).distance);
  EXPECT_LE(worst, 2.0 * o.max_error);
  for (const Eigen::Vector3d& v : r.mesh.vertices) EXPECT_NEAR(v.norm(), 0.03, 1e-9);
}

TEST(MeshSimplify, AMeshWithinTheBudgetIsUnchanged) {
  const TriangleMesh m = make_cylinder(0.02, 0.1, 32);
  const SimplifyResult r = simplify_mesh(m);
  EXPECT_FALSE(r.simplified);
  EXPECT_EQ(r.mesh.triangles, m.triangles);
  EXPECT_EQ(r.mesh.vertices, m.vertices);
  EXPECT_EQ(r.error, 0.0);
}

TEST(MeshSimplify, ATriangleSoupIsWeldedFirst) {
  // the sphere with a vertex per triangle corner, as an STL file gives it
  const TriangleMesh fine = make_sphere(0.03, 6);
  TriangleMesh soup;
  for (const Eigen::Vector3i& t : fine.triangles) {
    const int b = static_cast<int>(soup.vertices.size());
    for (int k = 0; k < 3; ++k) soup.vertices.push_back(fine.vertices[static_cast<size_t>(t[k])]);
    soup.triangles.emplace_back(b, b + 1, b + 2);
  }
  SimplifyOptions o;
  o.max_triangles = 20000;
  const SimplifyResult r = simplify_mesh(soup, o);
  ASSERT_TRUE(r.simplified);
  EXPECT_LE(static_cast<int>(r.mesh.triangles.size()), o.max_triangles);
  EXPECT_TRUE(mesh_properties(r.mesh).closed);
}

TEST(MeshSimplify, BadOptionsAreInputErrors) {
  const TriangleMesh m = make_sphere(0.03, 2);
  SimplifyOptions o;
  o.max_triangles = 3;
  EXPECT_THROW(simplify_mesh(m, o), InputError);
  o = {};
  o.max_error = 0.0;
  EXPECT_THROW(simplify_mesh(m, o), InputError);
  o.max_error = NAN;
  EXPECT_THROW(simplify_mesh(m, o), InputError);
}

}  // namespace
}  // namespace gs
