// tests of planner/include/graspsim/planner/sampling.h
#include <graspsim/planner/error.h>
#include <graspsim/planner/mesh_io.h>
#include <graspsim/planner/mesh_primitives.h>
#include <graspsim/planner/mesh_properties.h>
#include <graspsim/planner/sampling.h>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace gs {
namespace {

using Eigen::Vector3d;

// a box 0.4 x 0.1 x 0.1: the two big-area axes get counts proportional to their area
TEST(Sampling, AreaProportional) {
  const TriangleMesh box = make_box(Vector3d(0.4, 0.1, 0.1));
  std::mt19937_64 rng(3);
  const auto s = sample_surface(box, 20000, rng);
  ASSERT_EQ(s.size(), 20000u);
  // faces with normal +-x have area 2 * 0.01 = 0.02 of the total 0.18
  int x_faces = 0;
  for (const auto& p : s) {
    if (std::abs(p.n.x()) > 0.9) ++x_faces;
    // on the surface, outward normal
    EXPECT_NEAR(std::max({std::abs(p.p.x()) / 0.2, std::abs(p.p.y()) / 0.05, std::abs(p.p.z()) / 0.05}), 1.0, 1e-9);
    EXPECT_GT(p.n.dot(p.p), 0.0);
  }
  const double expected = 20000.0 * 0.02 / 0.18;
  EXPECT_NEAR(x_faces, expected, 4.0 * std::sqrt(expected));
  // uniform within a face: the +z face halves (x < 0, x > 0) get equal counts
  int left = 0, right = 0;
  for (const auto& p : s) {
    if (p.n.z() > 0.9) (p.p.x() < 0 ? left : right)++;
  }
  EXPECT_NEAR(left, right, 4.0 * std::sqrt(left + right));
}

TEST(Sampling, SameSeedSameSamples) {
  const TriangleMesh sphere = make_sphere(0.05, 2);
  std::mt19937_64 a(42), b(42), c(43);
  const auto sa = sample_surface(sphere, 100, a), sb = sample_surface(sphere, 100, b), sc = sample_surface(sphere, 100, c);
  for (size_t i = 0; i < sa.size(); ++i) {
    EXPECT_EQ(sa[i].p, sb[i].p);
    EXPECT_EQ(sa[i].triangle, sb[i].triangle);
  }
  EXPECT_NE(sa[0].p, sc[0].p);
}

TEST(Sampling, DensityGivesAreaTimesDensity) {
  const TriangleMesh box = make_box(Vector3d(0.1, 0.1, 0.1));  // 0.06 m^2
  std::mt19937_64 rng(1);
  EXPECT_EQ(sample_surface_density(box, 1e4, rng).size(), 600u);
  EXPECT_THROW(sample_surface_density(box, 0.0, rng), InputError);
  EXPECT_THROW(sample_surface_density(box, 1e12, rng), InputError);
  EXPECT_THROW(sample_surface(box, -1, rng), InputError);
}

TEST(Sampling, WorksOnOpenMeshes) {
  const TriangleMesh open = load_mesh(std::string(GRASPSIM_TEST_DATA_DIR) + "/meshes/open_box.obj").mesh;
  std::mt19937_64 rng(5);
  const auto s = sample_surface(open, 500, rng);
  ASSERT_EQ(s.size(), 500u);
  for (const auto& p : s) {
    EXPECT_LT(p.p.z(), 1.0 - 1e-12 + 1e-9);  // never on the missing top face
    EXPECT_NEAR(p.n.norm(), 1.0, 1e-12);
  }
}

TEST(Sampling, DegenerateMeshIsAnInputError) {
  TriangleMesh m;
  m.name = "flat";
  m.vertices = {Vector3d::Zero(), Vector3d::UnitX(), 2 * Vector3d::UnitX()};
  m.triangles = {Eigen::Vector3i(0, 1, 2)};
  std::mt19937_64 rng(1);
  EXPECT_THROW(sample_surface(m, 10, rng), InputError);
}

}  // namespace
}  // namespace gs
