// tests of planner/include/graspsim/planner/shape_features.h
#include <graspsim/planner/error.h>
#include <graspsim/planner/mesh_primitives.h>
#include <graspsim/planner/shape_features.h>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <numbers>
#include <random>

namespace gs {
namespace {

using Eigen::Vector3d;
constexpr double kPi = std::numbers::pi;

TEST(ShapeFeatures, AngleDefinitions) {
  // two points on opposite sides of a sphere, outward normals: d = 2r, theta1 = pi (n_i
  // points away from j), theta2 = 0 -> canonical order keeps theta1 + theta2 <= pi
  const Vector3d f = pair_feature(Vector3d(-1, 0, 0), Vector3d(-1, 0, 0), Vector3d(1, 0, 0), Vector3d(1, 0, 0));
  EXPECT_NEAR(f[0], 2.0, 1e-12);
  EXPECT_NEAR(f[1] + f[2], kPi, 1e-12);
  // coplanar patch: normals perpendicular to the joining vector
  const Vector3d g = pair_feature(Vector3d(0, 0, 0), Vector3d(0, 0, 1), Vector3d(0.1, 0, 0), Vector3d(0, 0, 1));
  EXPECT_NEAR(g[1], kPi / 2, 1e-12);
  EXPECT_NEAR(g[2], kPi / 2, 1e-12);
  // the order of the pair does not matter
  const Vector3d n1 = Vector3d(0.3, 0.2, 1).normalized(), n2 = Vector3d(-0.5, 0.1, 0.7).normalized();
  const Vector3d ab = pair_feature(Vector3d(0, 0, 0), n1, Vector3d(0.05, 0.02, 0.01), n2);
  const Vector3d ba = pair_feature(Vector3d(0.05, 0.02, 0.01), n2, Vector3d(0, 0, 0), n1);
  EXPECT_NEAR((ab - ba).norm(), 0.0, 1e-12);
  EXPECT_LE(ab[1] + ab[2], kPi + 1e-12);
}

TEST(ShapeFeatures, InvariantUnderRigidMotion) {
  std::mt19937_64 rng(9);
  std::vector<SurfaceSample> s = sample_surface(make_cylinder(0.03, 0.1), 40, rng);
  const FeatureSet a = compute_features(s);
  ASSERT_EQ(a.size(), 40 * 39 / 2);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(1.1, Vector3d(0.2, -0.7, 0.4).normalized()).toRotationMatrix();
  X.translation() = Vector3d(0.3, -1.2, 0.05);
  for (auto& p : s) {
    p.p = X * p.p;
    p.n = X.linear() * p.n;
  }
  const FeatureSet b = compute_features(s);
  for (int i = 0; i < a.size(); ++i) EXPECT_NEAR((a.f[i] - b.f[i]).norm(), 0.0, 1e-9);
}

TEST(ShapeFeatures, WeightedDifference) {
  FeatureOptions o;
  o.distance_scale = 0.01;
  EXPECT_NEAR(feature_difference(Vector3d(0.05, 1, 1), Vector3d(0.06, 1, 1), o), 1.0, 1e-12);
  EXPECT_NEAR(feature_difference(Vector3d(0.05, 1, 1), Vector3d(0.05, 1.3, 1.4), o), 0.5, 1e-12);
  o.distance_scale = 0.02;
  EXPECT_NEAR(feature_difference(Vector3d(0.05, 1, 1), Vector3d(0.06, 1, 1), o), 0.5, 1e-12);
  o.distance_scale = -1;
  EXPECT_THROW(validate(o), InputError);
}

}  // namespace
}  // namespace gs
