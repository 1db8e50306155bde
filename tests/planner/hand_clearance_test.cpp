// hand_clearance.h: the signed gap of every collider against shapes whose distances are known.
#include <graspsim/planner/error.h>
#include <graspsim/planner/hand_clearance.h>
#include <graspsim/planner/mesh_primitives.h>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "planner_fixtures.h"

#include <algorithm>
#include <limits>

namespace gs {
namespace {

using Eigen::Vector3d;

using test::hand;

// the palmar face of the rigid palm prisms lies at z_H = -0.19 hand breadth (models/hand.json)
double palmar_z() { return -0.19 * hand().size.breadth; }

// a slab under the flat hand whose top is d below the palmar face (d < 0: above it, overlapping)
TriangleMesh slab() { return make_box(Vector3d(0.4, 0.4, 0.04)); }
Eigen::Isometry3d hand_over_slab(double d) {
  Eigen::Isometry3d X_OH = Eigen::Isometry3d::Identity();
  X_OH.translation() = Vector3d(-0.08, 0.0, 0.02 - palmar_z() + d);
  return X_OH;
}

TEST(HandClearance, PalmGapOverAFlatSurfaceIsItsHeightAndItsDepthWhenPressedIn) {
  const MeshDistance object(slab());
  KinematicState st;
  forward_kinematics(hand().tree, hand().posture("flat"), &st);
  for (double d : {0.004, 0.0005, -0.002, -0.006}) {
    const auto cs = hand_clearances(hand(), st, object, hand_over_slab(d));
    ASSERT_EQ(cs.size(), hand().capsules.size() + hand().convexes.size());
    for (const ColliderClearance& c : cs) {
      if (c.name != "palm_radial" && c.name != "palm_carpus") continue;
      EXPECT_FALSE(c.capsule);
      EXPECT_EQ(c.finger, -1);
      EXPECT_NEAR(c.gap, d, 1e-9) << c.name << " at d = " << d;
    }
  }
}

TEST(HandClearance, CapsuleGapIsTheAxisHeightMinusTheRadius) {
  const MeshDistance object(slab());
  KinematicState st;
  forward_kinematics(hand().tree, hand().posture("flat"), &st);
  const Eigen::Isometry3d X_OH = hand_over_slab(0.003);
  const auto cs = hand_clearances(hand(), st, object, X_OH);
  for (size_t i = 0; i < hand().capsules.size(); ++i) {
    const HandCapsule& c = hand().capsules[i];
    const Vector3d a = X_OH * point_position(st, c.link, c.p0_L), b = X_OH * point_position(st, c.link, c.p1_L);
    const double expected = std::min(a.z(), b.z()) - 0.02 - c.radius;  // the slab's top is z = 0.02
    if (expected > 0.01) {
      EXPECT_TRUE(std::isinf(cs[i].gap)) << c.name;  // beyond max_gap: not resolved
    } else {
      EXPECT_NEAR(cs[i].gap, expected, 1e-7) << c.name;
    }
    EXPECT_TRUE(cs[i].capsule);
    EXPECT_EQ(cs[i].name, c.name);
  }
}

TEST(HandClearance, AnEdgeBetweenSurfacePointsIsSeenByTheVertexTest) {
  // a thin bar (2 mm) across the palm, its top 1.5 mm into the palm prism: no grid point of
  // the palmar face need lie over the bar, its vertices inside the prism give the depth
  const TriangleMesh bar = make_box(Vector3d(0.002, 0.3, 0.002));
  const MeshDistance object(bar);
  KinematicState st;
  forward_kinematics(hand().tree, hand().posture("flat"), &st);
  Eigen::Isometry3d X_OH = Eigen::Isometry3d::Identity();
  X_OH.translation() = Vector3d(-0.05, 0.0, 0.001 - palmar_z() - 0.0015);
  HandClearanceOptions o;
  o.convex_step = 0.005;  // coarser than the bar
  for (const ColliderClearance& c : hand_clearances(hand(), st, object, X_OH, o)) {
    if (c.name == "palm_radial") {
      EXPECT_NEAR(c.gap, -0.0015, 1e-9);
    }
  }
}

TEST(HandClearance, DeepestOverlapIsZeroWhenNothingOverlaps) {
  const MeshDistance object(slab());
  KinematicState st;
  forward_kinematics(hand().tree, hand().posture("flat"), &st);
  int at = 7;
  EXPECT_EQ(deepest_overlap(hand_clearances(hand(), st, object, hand_over_slab(0.02)), &at), 0.0);
  EXPECT_EQ(at, -1);
  // the thenar (thumb metacarpal) lies below the palm's palmar face: 2 mm over the slab it dips in
  const auto cs = hand_clearances(hand(), st, object, hand_over_slab(0.002));
  const double depth = deepest_overlap(cs, &at);
  ASSERT_GE(at, 0);
  EXPECT_EQ(cs[static_cast<size_t>(at)].name, "thumb_metacarpal");
  EXPECT_NEAR(depth, -cs[static_cast<size_t>(at)].gap, 0.0);
}

TEST(HandClearance, BadOptionsAreRefusedQuotingTheValue) {
  const MeshDistance object(slab());
  KinematicState st;
  forward_kinematics(hand().tree, hand().neutral(), &st);
  HandClearanceOptions o;
  o.capsule_step = 0.0;
  try {
    hand_clearances(hand(), st, object, Eigen::Isometry3d::Identity(), o);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("capsule_step must be finite and > 0, got 0"), std::string::npos) << e.what();
  }
  o = {};
  o.max_gap = 1e-9 * -1;
  EXPECT_THROW(hand_clearances(hand(), st, object, Eigen::Isometry3d::Identity(), o), InputError);
}

}  // namespace
}  // namespace gs
