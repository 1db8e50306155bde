// Tests of the contact-force programs (planner/contact_forces.h) on cases mechanics solves in
// closed form: a two-finger pinch, a pinch under a torque, a three-point squeeze.
#include <graspsim/planner/contact_forces.h>
#include <graspsim/planner/error.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

namespace gs {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// two fingertips pinching a box across x at +-w, normals into the box
std::vector<Contact> pinch(double w) {
  return {{Eigen::Vector3d(-w, 0, 0), Eigen::Vector3d(1, 0, 0)}, {Eigen::Vector3d(w, 0, 0), Eigen::Vector3d(-1, 0, 0)}};
}

ContactForceOptions opts(double mu, double torsional = 0.0) {
  ContactForceOptions o;
  o.mu = mu;
  o.torsional = torsional;
  return o;
}

Eigen::Matrix<double, 6, 1> force(const Eigen::Vector3d& d) {
  Eigen::Matrix<double, 6, 1> w;
  w << d, Eigen::Vector3d::Zero();
  return w;
}

Eigen::Matrix<double, 6, 1> torque(const Eigen::Vector3d& a) {
  Eigen::Matrix<double, 6, 1> w;
  w << Eigen::Vector3d::Zero(), a;
  return w;
}

TEST(ContactForces, PinchSlipsUnderAPullAtTwiceMuF) {
  // a pull in the pinch plane: each contact resists mu F, less by at most cos(pi/16) (the
  // inscribed 16-gon: its edge midpoints lie at mu cos(pi/16) F, its corners at mu F)
  const double mu = 0.6, F = 5.0, low = std::cos(std::numbers::pi / 16);
  for (const Eigen::Vector3d& d : {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, 1, 1).normalized(),
                                   Eigen::Vector3d(0, -0.3, 1).normalized()}) {
    const auto r = breakaway_load(pinch(0.02), {F, F}, force(d), opts(mu));
    ASSERT_EQ(r.status, ContactForceStatus::kOk) << r.message;
    EXPECT_GE(r.value, 2.0 * mu * F * low - 1e-9) << d.transpose();
    EXPECT_LE(r.value, 2.0 * mu * F + 1e-9) << d.transpose();
  }
}

TEST(ContactForces, PushAlongThePinchAxisIsHeldByTheOppositeFinger) {
  // a push towards -x is balanced by the finger at -x (pushing +x) up to its bound; friction
  // adds nothing along the axis
  const auto r = breakaway_load(pinch(0.02), {5.0, 5.0}, force(-Eigen::Vector3d::UnitX()), opts(0.6));
  ASSERT_EQ(r.status, ContactForceStatus::kOk);
  EXPECT_NEAR(r.value, 5.0, 1e-6);
}

TEST(ContactForces, TorqueAboutThePinchAxisNeedsSoftFingers) {
  const auto hard = breakaway_load(pinch(0.02), {5.0, 5.0}, torque(Eigen::Vector3d::UnitX()), opts(0.6));
  ASSERT_EQ(hard.status, ContactForceStatus::kOk);
  EXPECT_NEAR(hard.value, 0.0, 1e-9);
  // soft fingers: 2 x torsional x F
  const auto soft = breakaway_load(pinch(0.02), {5.0, 5.0}, torque(Eigen::Vector3d::UnitX()), opts(0.6, 0.002));
  EXPECT_NEAR(soft.value, 2.0 * 0.002 * 5.0, 1e-9);
  // about z (across the pinch) the friction forces make a couple: 2 mu F w
  const auto across = breakaway_load(pinch(0.02), {5.0, 5.0}, torque(Eigen::Vector3d::UnitZ()), opts(0.6));
  EXPECT_GE(across.value, 2.0 * 0.6 * 5.0 * 0.02 * std::cos(std::numbers::pi / 16) - 1e-9);
  EXPECT_LE(across.value, 2.0 * 0.6 * 5.0 * 0.02 + 1e-9);
}

TEST(ContactForces, SqueezeOfAnOpposedPairIsTheSmallerBound) {
  // two opposed fingers can only press equally: the weaker one sets the squeeze
  const auto r = internal_squeeze(pinch(0.02), {3.0, 8.0}, opts(0.0));
  ASSERT_EQ(r.status, ContactForceStatus::kOk) << r.message;
  EXPECT_NEAR(r.fn[0], 3.0, 1e-6);
  EXPECT_NEAR(r.fn[1], 3.0, 1e-6);
  EXPECT_NEAR((r.f[0] + r.f[1]).norm(), 0.0, 1e-9);
}

TEST(ContactForces, ThePalmBalancesWhatTheFingersPress) {
  // two fingers pressing towards -y at x = +-w, the palm (unbounded) under them at y = -h
  const std::vector<Contact> c = {{Eigen::Vector3d(-0.01, 0.01, 0), Eigen::Vector3d(0, -1, 0)},
                                  {Eigen::Vector3d(0.01, 0.01, 0), Eigen::Vector3d(0, -1, 0)},
                                  {Eigen::Vector3d(0, -0.01, 0), Eigen::Vector3d(0, 1, 0)}};
  const auto r = internal_squeeze(c, {4.0, 4.0, kInf}, opts(0.5));
  ASSERT_EQ(r.status, ContactForceStatus::kOk);
  EXPECT_NEAR(r.fn[0], 4.0, 1e-6);
  EXPECT_NEAR(r.fn[1], 4.0, 1e-6);
  EXPECT_NEAR(r.fn[2], 8.0, 1e-6);
  EXPECT_NEAR(r.value, 2.0, 1e-6);
}

TEST(ContactForces, UnboundedContactsGiveAnUnboundedLoad) {
  const auto r = breakaway_load(pinch(0.02), {kInf, kInf}, force(Eigen::Vector3d::UnitZ()), opts(0.6));
  EXPECT_EQ(r.status, ContactForceStatus::kUnbounded);
}

TEST(ContactForces, BadInputIsRefusedNamingIt) {
  EXPECT_THROW(breakaway_load(pinch(0.02), {1.0, 1.0}, force(Eigen::Vector3d::UnitZ()), ContactForceOptions{}),
               InputError);  // mu not given
  EXPECT_THROW(breakaway_load(pinch(0.02), {1.0}, force(Eigen::Vector3d::UnitZ()), opts(0.5)), InputError);
  EXPECT_THROW(breakaway_load(pinch(0.02), {1.0, -1.0}, force(Eigen::Vector3d::UnitZ()), opts(0.5)), InputError);
  EXPECT_THROW(breakaway_load(pinch(0.02), {1.0, 1.0}, force(Eigen::Vector3d::Zero()), opts(0.5)), InputError);
  try {
    internal_squeeze(pinch(0.02), {1.0, 1.0}, opts(-0.1));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("mu = -0.1"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace gs
