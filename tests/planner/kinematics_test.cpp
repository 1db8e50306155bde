// tests of planner/include/graspsim/planner/kinematics.h
#include <graspsim/planner/error.h>
#include <graspsim/planner/kinematics.h>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace gs {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(Kinematics, DhTransformMatchesEquation21ByHand) {
  // theta = 90 deg, alpha = 90 deg, a = 2, d = 3: worked out by hand from Eq. 2.1:
  // [[0, 0, 1, 0], [1, 0, 0, 2], [0, 1, 0, 3]]
  DhParams dh{2.0, kPi / 2, 3.0, 0.0};
  const Eigen::Matrix4d m = dh_transform(dh, kPi / 2).matrix();
  Eigen::Matrix4d expected;
  expected << 0, 0, 1, 0,
              1, 0, 0, 2,
              0, 1, 0, 3,
              0, 0, 0, 1;
  EXPECT_TRUE(m.isApprox(expected, 1e-12)) << m;
  // theta0 adds to the joint angle
  DhParams dh0{2.0, kPi / 2, 3.0, kPi / 2};
  EXPECT_TRUE(dh_transform(dh0, 0.0).isApprox(dh_transform(dh, kPi / 2), 1e-12));
}

TEST(Kinematics, DhTransformIsRzTzTxRx) {
  DhParams dh{0.03, 0.4, -0.02, 0.1};
  const double q = 0.7;
  const Eigen::Isometry3d expected =
      Eigen::Isometry3d(Eigen::AngleAxisd(0.1 + q, Eigen::Vector3d::UnitZ())) *
      Eigen::Translation3d(0, 0, -0.02) * Eigen::Translation3d(0.03, 0, 0) *
      Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitX());
  EXPECT_TRUE(dh_transform(dh, q).isApprox(expected, 1e-12));
}

// a planar two-link arm in the xy plane: tip = (l1 c1 + l2 c12, l1 s1 + l2 s12)
KinematicTree kinematics_two_link(double l1, double l2) {
  KinematicTree t;
  KinematicJoint j1;
  j1.name = "j1";
  j1.dh.a = l1;
  j1.lower = -kPi;
  j1.upper = kPi;
  KinematicJoint j2 = j1;
  j2.name = "j2";
  j2.parent = 0;
  j2.dh.a = l2;
  t.joints = {j1, j2};
  return t;
}

TEST(Kinematics, TwoLinkChainByHand) {
  const KinematicTree t = kinematics_two_link(0.3, 0.2);
  KinematicState s;
  Eigen::VectorXd q(2);
  q << kPi / 6, kPi / 3;
  forward_kinematics(t, q, &s);
  const Eigen::Vector3d tip = point_position(s, 1, Eigen::Vector3d::Zero());
  EXPECT_NEAR(tip.x(), 0.3 * std::cos(kPi / 6) + 0.2 * std::cos(kPi / 2), 1e-12);
  EXPECT_NEAR(tip.y(), 0.3 * std::sin(kPi / 6) + 0.2 * std::sin(kPi / 2), 1e-12);
  EXPECT_NEAR(tip.z(), 0.0, 1e-12);
}

TEST(Kinematics, TreeBranchesShareTheirParent) {
  KinematicTree t = kinematics_two_link(0.3, 0.2);
  KinematicJoint j3 = t.joints[1];
  j3.name = "j3";
  j3.parent = 0;
  j3.dh.a = 0.1;
  t.joints.push_back(j3);
  KinematicState s;
  Eigen::VectorXd q(3);
  q << 0.0, kPi / 2, -kPi / 2;
  forward_kinematics(t, q, &s);
  EXPECT_TRUE(point_position(s, 1, Eigen::Vector3d::Zero()).isApprox(Eigen::Vector3d(0.3, 0.2, 0), 1e-12));
  EXPECT_TRUE(point_position(s, 2, Eigen::Vector3d::Zero()).isApprox(Eigen::Vector3d(0.3, -0.1, 0), 1e-12));
  EXPECT_TRUE(joint_moves_link(t, 0, 2));
  EXPECT_FALSE(joint_moves_link(t, 1, 2));
}

TEST(Kinematics, JacobianMatchesFiniteDifferencesOnARandomTree) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  KinematicTree t;
  for (int i = 0; i < 8; ++i) {
    KinematicJoint j;
    j.name = "j" + std::to_string(i);
    j.parent = i == 0 ? -1 : (i == 5 ? 1 : i - 1);  // a branch at link 1
    j.X_PJ = Eigen::Translation3d(0.01 * u(rng), 0.01 * u(rng), 0.01 * u(rng)) *
             Eigen::AngleAxisd(u(rng), Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized());
    j.dh = {0.05 * u(rng), u(rng), 0.02 * u(rng), u(rng)};
    j.sign = i % 3 == 0 ? -1.0 : 1.0;
    j.lower = -kPi;
    j.upper = kPi;
    t.joints.push_back(j);
  }
  t.validate();
  Eigen::VectorXd q(8);
  for (int i = 0; i < 8; ++i) q[i] = u(rng);
  const Eigen::Vector3d p_L(0.01, -0.02, 0.005);
  for (int link : {4, 7}) {
    KinematicState s;
    forward_kinematics(t, q, &s);
    const Eigen::Matrix3Xd J = point_jacobian(t, s, link, p_L);
    const double h = 1e-6;
    for (int j = 0; j < 8; ++j) {
      Eigen::VectorXd qp = q, qm = q;
      qp[j] += h;
      qm[j] -= h;
      KinematicState sp, sm;
      forward_kinematics(t, qp, &sp);
      forward_kinematics(t, qm, &sm);
      const Eigen::Vector3d fd =
          (point_position(sp, link, p_L) - point_position(sm, link, p_L)) / (2 * h);
      EXPECT_LT((J.col(j) - fd).norm(), 1e-8) << "link " << link << " joint " << j;
    }
  }
}

TEST(Kinematics, ValidateRejectsBadTrees) {
  KinematicTree t = kinematics_two_link(0.3, 0.2);
  t.joints[1].parent = 1;
  EXPECT_THROW(t.validate(), InputError);
  t = kinematics_two_link(0.3, 0.2);
  t.joints[0].lower = 1.0;
  t.joints[0].upper = 0.0;
  EXPECT_THROW(t.validate(), InputError);
  t = kinematics_two_link(0.3, 0.2);
  t.joints[0].dh.a = std::nan("");
  EXPECT_THROW(t.validate(), InputError);
}

}  // namespace
}  // namespace gs
