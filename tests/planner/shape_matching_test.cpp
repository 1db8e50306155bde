// tests of planner/include/graspsim/planner/shape_matching.h
#include <graspsim/planner/error.h>
#include <graspsim/planner/grasp_database.h>
#include <graspsim/planner/mesh_primitives.h>
#include <graspsim/planner/shape_matching.h>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "planner_fixtures.h"

#include <cstdio>
#include <random>
#include <string>

namespace gs {
namespace {

using Eigen::Vector3d;

using test::db;
using test::hand;

int rank_of(const std::vector<GraspMatch>& r, const std::string& name) {
  for (size_t i = 0; i < r.size(); ++i) {
    if (r[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

std::vector<GraspMatch> rank_mesh(const TriangleMesh& m, int count, uint64_t seed) {
  std::mt19937_64 rng(seed);
  const ObjectFeatureIndex idx(sample_surface(m, count, rng));
  const auto r = rank_grasps(db(), idx);
  std::printf("ranking on %s:", m.name.c_str());
  for (const auto& g : r) std::printf(" %s(%.2f)", g.name.c_str(), g.score);
  std::printf("\n");
  return r;
}

TEST(ShapeMatching, NearestFeatureIsExact) {
  std::mt19937_64 rng(2);
  const auto s = sample_surface(make_box(Vector3d(0.1, 0.05, 0.02)), 60, rng);
  const ObjectFeatureIndex idx(s);
  ASSERT_EQ(idx.features().size(), 60 * 59 / 2);
  // brute force nearest over every object feature
  const Vector3d q(0.04, 1.2, 0.9);
  double best = 1e300;
  for (const auto& f : idx.features().f) best = std::min(best, feature_difference(q, f));
  // the grid ranks candidates in float with a polynomial acos (2e-8 rad): the feature found
  // is the exact nearest or one within 1e-5 of it, and its reported difference is exact
  int at = -1;
  const double d = idx.nearest(q, &at);
  EXPECT_NEAR(d, best, 1e-5);
  EXPECT_GE(d, best - 1e-12);
  EXPECT_NEAR(feature_difference(q, idx.features().f[at]), d, 1e-12);
}

// the contact samples of a grasp, used as an object, are matched by that grasp best
TEST(ShapeMatching, HandShapeMatchesItsOwnGraspBest) {
  for (const GraspShape& g : db().grasps) {
    const ObjectFeatureIndex idx(g.samples_H);
    const auto r = rank_grasps(db(), idx);
    EXPECT_EQ(r[0].name, g.name) << "ranked first: " << r[0].name;
    EXPECT_NEAR(r[rank_of(r, g.name)].dissimilarity, 0.0, 1e-9);
  }
}

TEST(ShapeMatching, CylinderPrefersAPowerWrapToAPinch) {
  const auto r = rank_mesh(make_cylinder(0.02, 0.2, 64, "cylinder_r20"), 1000, 1);
  int best_wrap = 1000;
  for (const char* w : {"small_diameter", "medium_wrap", "adducted_thumb", "light_tool", "large_diameter"}) {
    best_wrap = std::min(best_wrap, rank_of(r, w));
  }
  EXPECT_LT(best_wrap, rank_of(r, "thumb_index"));
  EXPECT_LT(best_wrap, rank_of(r, "thumb_2_finger"));
  EXPECT_LT(best_wrap, 3);
}

TEST(ShapeMatching, SphereRanksASphericalGraspNearTheTop) {
  const auto r = rank_mesh(make_sphere(0.04, 4, "sphere_r40"), 1000, 1);
  const int best = std::min({rank_of(r, "power_sphere"), rank_of(r, "precision_sphere"), rank_of(r, "tripod")});
  EXPECT_LT(best, 3);
}

TEST(ShapeMatching, SameSeedSameRanking) {
  const TriangleMesh m = make_cylinder(0.03, 0.12);
  const auto a = rank_mesh(m, 400, 7), b = rank_mesh(m, 400, 7);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].name, b[i].name);
    EXPECT_EQ(a[i].score, b[i].score);
  }
}

// queries far outside the object's feature range (hand features longer than the object) and
// objects of different sizes still find the exact nearest feature (the grid's shell search)
TEST(ShapeMatching, NearestFeatureMatchesBruteForceEverywhere) {
  std::mt19937_64 rng(5);
  for (const TriangleMesh& m : {make_sphere(0.01, 2), make_box(Vector3d(0.2, 0.03, 0.01))}) {
    const ObjectFeatureIndex idx(sample_surface(m, 150, rng));
    for (const Vector3d& q : {Vector3d(0.15, 0.3, 2.5), Vector3d(0.0, 0.0, 0.0), Vector3d(0.05, 3.0, 0.1),
                              Vector3d(0.5, 1.5, 1.5)}) {
      double best = 1e300;
      for (const auto& f : idx.features().f) best = std::min(best, feature_difference(q, f));
      EXPECT_NEAR(idx.nearest(q), best, 1e-5) << m.name << " q " << q.transpose();
    }
  }
}

// on a sphere every feature lies on one curve (t1 + t2 = pi), so a few grid cells hold
// thousands of features and the search goes through their bins: still the exact nearest, for
// queries near the curve, far from it and outside the feature range
TEST(ShapeMatching, NearestFeatureIsExactInCrowdedCells) {
  std::mt19937_64 rng(11);
  const ObjectFeatureIndex idx(sample_surface(make_sphere(0.04, 3), 1000, rng));
  const auto& f = idx.features().f;
  std::uniform_real_distribution<double> d(0.0, 0.09), a(0.0, 3.2);
  std::vector<Vector3d> queries;
  for (int k = 0; k < 30; ++k) queries.emplace_back(d(rng), a(rng), a(rng));
  for (int k = 0; k < 10; ++k) {
    // on the curve and next to it
    const Vector3d g = f[static_cast<size_t>(rng() % f.size())];
    queries.push_back(g);
    queries.push_back(g + Vector3d(1e-4, 1e-3, -2e-3));
  }
  queries.emplace_back(0.3, 0.1, 0.1);
  for (const Vector3d& q : queries) {
    double best = 1e300;
    for (const auto& g : f) best = std::min(best, feature_difference(q, g));
    const double got = idx.nearest(q);
    EXPECT_NEAR(got, best, 1e-5) << "q " << q.transpose();
    EXPECT_GE(got, best - 1e-12);
  }
}

TEST(ShapeMatching, BadOptionsAreInputErrors) {
  std::mt19937_64 rng(2);
  const ObjectFeatureIndex idx(sample_surface(make_sphere(0.03), 50, rng));
  MatchOptions o;
  o.missing_contact_cost = -1;
  EXPECT_THROW(rank_grasps(db(), idx, o), InputError);
  EXPECT_THROW(ObjectFeatureIndex(std::vector<SurfaceSample>(1)), InputError);
}

}  // namespace
}  // namespace gs
