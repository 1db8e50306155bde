// palm_seating.h: the wrist moved along the palm normal until the palm just touches.
#include <graspsim/planner/error.h>
#include <graspsim/planner/hand_clearance.h>
#include <graspsim/planner/mesh_primitives.h>
#include <graspsim/planner/palm_seating.h>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "planner_fixtures.h"

#include <algorithm>

namespace gs {
namespace {

using Eigen::Vector3d;

using test::hand;

// the flat hand over a slab whose top is d below the palm's palmar face (d < 0: pressed in)
struct Scene {
  TriangleMesh mesh = make_box(Vector3d(0.4, 0.4, 0.04));
  MeshDistance object{mesh};
  KinematicState st;
  Scene() { forward_kinematics(hand().tree, hand().posture("flat"), &st); }
  // the palm prisms' smallest gap at pose(d)
  double palm_gap(double d) const {
    HandClearanceOptions o;
    o.capsules = false;
    double g = 1e9;
    for (const ColliderClearance& c : hand_clearances(hand(), st, object, pose(d), o)) g = std::min(g, c.gap);
    return g;
  }
  Eigen::Isometry3d pose(double d) const {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = Vector3d(-0.08, 0.0, 0.02 + 0.19 * hand().size.breadth + d);
    return X;
  }
};

TEST(PalmSeating, APalmPressedInBacksOffUntilItJustTouches) {
  const Scene s;
  const PalmSeatOptions o;
  const PalmSeatResult r = seat_palm(hand(), s.st, s.object, s.pose(-0.005), false, o);
  EXPECT_EQ(r.status, PalmSeatStatus::kBackedOff);
  EXPECT_NEAR(r.gap_before, s.palm_gap(-0.005), 1e-12);
  EXPECT_LT(r.gap_before, -0.005 + 1e-9);
  EXPECT_GE(r.gap, 0.5 * o.touch_tolerance);
  EXPECT_LE(r.gap, 0.5 * o.touch_tolerance + o.resolution);
  EXPECT_NEAR(r.offset, r.gap - r.gap_before, 1e-9);  // along +z_H, the back of the hand
  EXPECT_NEAR((r.X_OH.translation() - s.pose(-0.005).translation()).z(), r.offset, 1e-12);
}

TEST(PalmSeating, ANeededPalmThatHoversComesDownToTouch) {
  const Scene s;
  const PalmSeatOptions o;
  const PalmSeatResult r = seat_palm(hand(), s.st, s.object, s.pose(0.008), true, o);
  EXPECT_EQ(r.status, PalmSeatStatus::kApproached);
  EXPECT_GE(r.gap, 0.0);
  EXPECT_LE(r.gap, o.touch_tolerance);
  EXPECT_NEAR(r.offset, r.gap - r.gap_before, 1e-9);
}

TEST(PalmSeating, APalmThatIsNotNeededIsLeftWhereItIs) {
  const Scene s;
  const PalmSeatResult r = seat_palm(hand(), s.st, s.object, s.pose(0.008), false);
  EXPECT_EQ(r.status, PalmSeatStatus::kUnchanged);
  EXPECT_EQ(r.offset, 0.0);
  EXPECT_TRUE(r.X_OH.isApprox(s.pose(0.008)));
}

TEST(PalmSeating, OutOfRangeMovesAreReportedAndLeaveThePose) {
  const Scene s;
  PalmSeatOptions o;
  o.max_approach = 0.005;
  PalmSeatResult r = seat_palm(hand(), s.st, s.object, s.pose(0.009), true, o);
  EXPECT_EQ(r.status, PalmSeatStatus::kCannotReach);
  EXPECT_TRUE(r.X_OH.isApprox(s.pose(0.009)));
  o = {};
  o.max_backoff = 0.002;
  r = seat_palm(hand(), s.st, s.object, s.pose(-0.006), false, o);
  EXPECT_EQ(r.status, PalmSeatStatus::kCannotClear);
  EXPECT_TRUE(r.X_OH.isApprox(s.pose(-0.006)));
  o = {};
  o.touch_tolerance = -1.0;
  EXPECT_THROW(seat_palm(hand(), s.st, s.object, s.pose(0.0), true, o), InputError);
}

}  // namespace
}  // namespace gs
