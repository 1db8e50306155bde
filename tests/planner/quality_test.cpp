// Grasp quality (Ferrari-Canny epsilon): analytic cases, invariances, monotonicity, the
// thesis's planar example, statuses, input errors, and the exact solver against qhull.
#include <graspsim/planner/error.h>
#include <graspsim/planner/quality.h>
#include <graspsim/planner/quality_qhull.h>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <cmath>
#include <numbers>
#include <random>

namespace gs {
namespace {

using Eigen::Vector3d;
using Eigen::VectorXd;

// relative difference with a floor at the wrench scale (wrenches here are O(1))
double rel(double a, double b) {
  return std::abs(a - b) / std::max({std::abs(a), std::abs(b), 1e-12});
}

// n contacts on a sphere of radius r about c, normals inward with a random tilt
std::vector<Contact> sphere_grasp(int n, double r, const Vector3d& c, std::mt19937_64& rng,
                                  double tilt = 0.3) {
  std::normal_distribution<double> g;
  std::vector<Contact> out;
  for (int i = 0; i < n; ++i) {
    Vector3d d(g(rng), g(rng), g(rng));
    d.normalize();
    Vector3d nrm = -d + tilt * Vector3d(g(rng), g(rng), g(rng));
    out.push_back({c + r * d, nrm.normalized()});
  }
  return out;
}

// closed axis-aligned box mesh [lo, hi], outward counter-clockwise triangles
TriangleMesh box_mesh(const Vector3d& lo, const Vector3d& hi, bool open_top = false) {
  TriangleMesh m;
  m.name = "box";
  for (int i = 0; i < 8; ++i)
    m.vertices.push_back(Vector3d(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(),
                                  i & 4 ? hi.z() : lo.z()));
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (int f = 0; f < 6; ++f) {
    if (open_top && f == 1) continue;  // the z = hi face
    m.triangles.push_back({quads[f][0], quads[f][1], quads[f][2]});
    m.triangles.push_back({quads[f][0], quads[f][2], quads[f][3]});
  }
  return m;
}

TEST(QualityWrenches, PyramidConventionIsExact) {
  // n = z: |n.x| = |n.y| = 0 tie -> a = x; t1 = z x x = y; t2 = z x y = -x
  QualityOptions o;
  o.mu = 0.5;
  o.edges = 4;
  o.com = Vector3d::Zero();
  o.torque_scale = 2.0;
  const GraspWrenches gw = grasp_wrenches({{Vector3d(1, 0, 0), Vector3d(0, 0, 3)}}, o);
  ASSERT_EQ(gw.wrenches.size(), 4u);
  // edge 0: f = n + mu t1 = (0, .5, 1); tau = r x f / L = (0, -1, .5) / 2
  VectorXd w0(6);
  w0 << 0, 0.5, 1, 0, -0.5, 0.25;
  EXPECT_LT((gw.wrenches[0] - w0).norm(), 1e-15);
  // edge 1 (angle pi/2): f = n + mu t2 = (-.5, 0, 1); tau = (1,0,0) x f / 2 = (0,-1,0)/2
  VectorXd w1(6);
  w1 << -0.5, 0, 1, 0, -0.5, 0;
  EXPECT_LT((gw.wrenches[1] - w1).norm(), 1e-15);
  // a normal of length 3 is normalised with a warning
  ASSERT_EQ(gw.warnings.size(), 1u);
  EXPECT_NE(gw.warnings[0].find("contacts[0].n"), std::string::npos);
  // every edge satisfies f.n = 1 (Eq. 6.3)
  for (const auto& w : gw.wrenches) EXPECT_NEAR(w(2), 1.0, 1e-15);
}

TEST(QualityWrenches, PlanarConvention) {
  QualityOptions o;
  o.planar = true;
  o.mu = 0.25;
  o.com = Vector3d(0, 0, 5);  // z ignored in planar mode
  o.torque_scale = 1.0;
  const GraspWrenches gw = grasp_wrenches({{Vector3d(2, 0, 7), Vector3d(-1, 0, 0)}}, o);
  ASSERT_EQ(gw.wrenches.size(), 2u);
  // t = (-n_y, n_x) = (0, -1); f0 = n + mu t = (-1, -.25); tau = r_x f_y - r_y f_x = -.5
  EXPECT_LT((gw.wrenches[0] - Eigen::Vector3d(-1, -0.25, -0.5)).norm(), 1e-15);
  EXPECT_LT((gw.wrenches[1] - Eigen::Vector3d(-1, 0.25, 0.5)).norm(), 1e-15);
}

TEST(QualityAnalytic, FrictionlessCubeFaceCentresAreDegenerate) {
  // six frictionless contacts at the face centres of a cube: every force passes through
  // the centre, no torque can be resisted: the wrenches span only the 3 force dimensions
  std::vector<Contact> cs;
  for (int k = 0; k < 3; ++k)
    for (int s : {1, -1}) {
      Vector3d p = Vector3d::Zero();
      p(k) = 0.05 * s;
      cs.push_back({p, -p.normalized()});
    }
  QualityOptions o;
  o.mu = 0.0;
  const QualityResult r = grasp_quality(cs, o);
  EXPECT_EQ(r.status, QualityStatus::kDegenerate);
  EXPECT_EQ(r.epsilon, 0.0);
  EXPECT_FALSE(r.force_closure);
  EXPECT_EQ(r.rank, 3);
  EXPECT_EQ(r.signed_distance, 0.0);  // the origin is inside the flat (force) octahedron
  const QualityResult q = grasp_quality_qhull(cs, o);
  EXPECT_EQ(q.status, QualityStatus::kDegenerate);
  EXPECT_EQ(q.rank, 3);
}

TEST(QualityAnalytic, TwelveFrictionlessCubeContacts) {
  // cube [-1,1]^3, two frictionless contacts per face offset by c: faces +-x at
  // (+-1, 0, +-c), +-y at (+-c, +-1, 0), +-z at (0, +-c, +-1). The wrenches are
  // (+-e_x, +-c' e_y), (+-e_y, +-c' e_z), (+-e_z, +-c' e_x) with c' = c/L, L = sqrt(1+c^2):
  // the free sum of three rectangles [+-1]x[+-c'] in orthogonal planes. Its polar is the
  // product of three diamonds; the farthest polar vertex has norm sqrt(3)/c', so
  // epsilon = c'/sqrt(3) with the nearest facet normal (0,0,0,+-1,+-1,+-1)/sqrt(3).
  const double c = 0.5;
  std::vector<Contact> cs;
  for (int s : {1, -1})
    for (int t : {1, -1}) {
      cs.push_back({Vector3d(s, 0, t * c), Vector3d(-s, 0, 0)});
      cs.push_back({Vector3d(t * c, s, 0), Vector3d(0, -s, 0)});
      cs.push_back({Vector3d(0, t * c, s), Vector3d(0, 0, -s)});
    }
  QualityOptions o;
  o.mu = 0.0;
  o.compute_volume = true;
  const QualityResult r = grasp_quality(cs, o);
  const double cp = c / std::sqrt(1 + c * c);
  ASSERT_EQ(r.status, QualityStatus::kOk) << r.message;
  EXPECT_TRUE(r.force_closure);
  EXPECT_NEAR(r.torque_scale, std::sqrt(1 + c * c), 1e-15);
  EXPECT_NEAR(r.epsilon, cp / std::sqrt(3.0), 1e-13);
  EXPECT_EQ(r.signed_distance, r.epsilon);
  ASSERT_EQ(r.weakest_direction.size(), 6);
  EXPECT_NEAR(r.weakest_direction.head<3>().norm(), 0.0, 1e-12);
  for (int k = 3; k < 6; ++k)
    EXPECT_NEAR(std::abs(r.weakest_direction(k)), 1 / std::sqrt(3.0), 1e-12);
  // volume of the free sum of three 2-D bodies of area 4c' each: (2! 2! 2! / 6!) * (4c')^3
  ASSERT_TRUE(r.volume.has_value());
  EXPECT_NEAR(*r.volume, 8.0 / 720.0 * std::pow(4 * cp, 3), 1e-12);
}

TEST(QualityAnalytic, CrossPolytopeAndCube) {
  std::vector<VectorXd> cross, cube;
  for (int k = 0; k < 6; ++k)
    for (int s : {1, -1}) cross.push_back(s * VectorXd::Unit(6, k));
  for (int m = 0; m < 64; ++m) {
    VectorXd v(6);
    for (int k = 0; k < 6; ++k) v(k) = (m >> k) & 1 ? 1.0 : -1.0;
    cube.push_back(v);
  }
  const QualityResult a = wrench_hull_quality(cross, true);
  ASSERT_EQ(a.status, QualityStatus::kOk);
  EXPECT_NEAR(a.epsilon, 1 / std::sqrt(6.0), 1e-14);
  EXPECT_NEAR(*a.volume, 64.0 / 720.0, 1e-12);
  const QualityResult b = wrench_hull_quality(cube, true);
  EXPECT_NEAR(b.epsilon, 1.0, 1e-14);
  EXPECT_NEAR(*b.volume, 64.0, 1e-10);
}

TEST(QualityAnalytic, OriginOutsideGivesNegativeSignedDistance) {
  // the cross-polytope of radius 1 in the hyperplane x0 = 2, plus 3 e0: the nearest hull
  // point is 2 e0
  std::vector<VectorXd> w;
  for (int k = 1; k < 6; ++k)
    for (int s : {1, -1}) w.push_back(2 * VectorXd::Unit(6, 0) + s * VectorXd::Unit(6, k));
  w.push_back(3 * VectorXd::Unit(6, 0));
  const QualityResult r = wrench_hull_quality(w);
  EXPECT_EQ(r.status, QualityStatus::kOk);
  EXPECT_FALSE(r.force_closure);
  EXPECT_EQ(r.epsilon, 0.0);
  EXPECT_NEAR(r.signed_distance, -2.0, 1e-14);
  EXPECT_NEAR((r.weakest_direction + VectorXd::Unit(6, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(wrench_hull_quality_qhull(w, false).signed_distance, -2.0, 1e-12);
}

TEST(QualityAnalytic, TwoAntipodalContactsAreNotForceClosure) {
  // with friction, two antipodal contacts cannot resist torque about their common axis
  QualityOptions o;
  o.mu = 1.0;
  const std::vector<Contact> cs = {{Vector3d(0.02, 0, 0), Vector3d(-1, 0, 0)},
                                   {Vector3d(-0.02, 0, 0), Vector3d(1, 0, 0)}};
  const QualityResult r = grasp_quality(cs, o);
  EXPECT_EQ(r.status, QualityStatus::kDegenerate);
  EXPECT_EQ(r.rank, 5);
  EXPECT_EQ(r.epsilon, 0.0);
  EXPECT_FALSE(r.force_closure);
  // the origin lies in the flat hull: torque about x is the missing direction
  EXPECT_EQ(r.signed_distance, 0.0);
  EXPECT_NEAR(std::abs(r.weakest_direction(3)), 1.0, 1e-9);
}

TEST(QualityStatus, DegenerateFamilies) {
  QualityOptions o;
  // one contact
  QualityResult r = grasp_quality({{Vector3d(0.01, 0, 0), Vector3d(-1, 0, 0)}}, o);
  EXPECT_EQ(r.status, QualityStatus::kDegenerate);
  EXPECT_EQ(r.rank, 2);  // the m = 8 edges span a 2-flat
  EXPECT_LT(r.signed_distance, 0.0);
  EXPECT_EQ(r.epsilon, 0.0);
  EXPECT_FALSE(r.message.empty());
  // collinear contacts (on the x axis): no torque about x
  std::vector<Contact> line;
  for (int i = 0; i < 6; ++i)
    line.push_back({Vector3d(0.01 * i - 0.03, 0, 0),
                    Vector3d(0, std::cos(i), std::sin(i)).normalized()});
  r = grasp_quality(line, o);
  EXPECT_EQ(r.status, QualityStatus::kDegenerate);
  EXPECT_LE(r.rank, 5);
  EXPECT_EQ(wrench_hull_quality_qhull(grasp_wrenches(line, o).wrenches).status,
            QualityStatus::kDegenerate);
  // mu = 0 with 4 contacts: 4 distinct wrench points span at most 3 dimensions
  o.mu = 0.0;
  std::mt19937_64 rng(5);
  r = grasp_quality(sphere_grasp(4, 0.03, Vector3d::Zero(), rng), o);
  EXPECT_EQ(r.status, QualityStatus::kDegenerate);
  EXPECT_EQ(r.rank, 3);
}

TEST(QualityStatus, DuplicatedContactsChangeNothing) {
  std::mt19937_64 rng(11);
  auto cs = sphere_grasp(8, 0.03, Vector3d::Zero(), rng);
  const QualityResult a = grasp_quality(cs);
  auto dup = cs;
  dup.insert(dup.end(), cs.begin(), cs.begin() + 4);
  const QualityResult b = grasp_quality(dup);
  EXPECT_EQ(a.status, b.status);
  EXPECT_LT(rel(a.signed_distance, b.signed_distance), 1e-12);
}

TEST(QualityInvariance, PermutationOfContacts) {
  std::mt19937_64 rng(3);
  for (int t = 0; t < 10; ++t) {
    auto cs = sphere_grasp(10, 0.04, Vector3d(0.1, 0, 0.2), rng);
    QualityOptions o;
    o.com = Vector3d(0.1, 0, 0.2);
    const QualityResult a = grasp_quality(cs, o);
    std::shuffle(cs.begin(), cs.end(), rng);
    const QualityResult b = grasp_quality(cs, o);
    EXPECT_EQ(a.status, b.status);
    EXPECT_LT(rel(a.signed_distance, b.signed_distance), 1e-12);
  }
}

TEST(QualityInvariance, RigidMotionWithCom) {
  // translations and the 24 axis-permuting rotations map the friction pyramids onto each
  // other exactly (even edge count), so epsilon is unchanged to rounding; a general
  // rotation turns each pyramid about its normal (see docs/quality.md), which the wrench
  // hull itself is invariant to under the block rotation diag(R, R)
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g;
  Eigen::Matrix3d perm;
  perm << 0, -1, 0, 0, 0, 1, -1, 0, 0;  // det +1
  for (int t = 0; t < 10; ++t) {
    const Vector3d com(g(rng), g(rng), g(rng));
    auto cs = sphere_grasp(9, 0.05, com, rng);
    QualityOptions o;
    o.com = com;
    const QualityResult a = grasp_quality(cs, o);
    const Vector3d shift(0.3, -2.0, 1.5);
    auto moved = cs;
    for (auto& c : moved) {
      c.p = perm * c.p + shift;
      c.n = perm * c.n;
    }
    QualityOptions o2 = o;
    o2.com = perm * com + shift;
    const QualityResult b = grasp_quality(moved, o2);
    EXPECT_EQ(a.status, b.status);
    EXPECT_LT(rel(a.signed_distance, b.signed_distance), 1e-9);
    // general rotation of the wrench set itself
    const Eigen::Matrix3d R =
        Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized().toRotationMatrix();
    auto w = grasp_wrenches(cs, o).wrenches;
    for (auto& x : w) {
      x.head<3>() = R * x.head<3>().eval();
      x.tail<3>() = R * x.tail<3>().eval();
    }
    EXPECT_LT(rel(wrench_hull_quality(w).signed_distance, a.signed_distance), 1e-9);
  }
}

TEST(QualityInvariance, ObjectScaleWithDefaultTorqueScale) {
  std::mt19937_64 rng(9);
  for (int t = 0; t < 5; ++t) {
    const auto cs = sphere_grasp(12, 1.0, Vector3d::Zero(), rng);
    const QualityResult ref = grasp_quality(cs);
    for (double s : {1e-4, 1e-2, 1e3}) {
      auto scaled = cs;
      for (auto& c : scaled) c.p *= s;
      const QualityResult r = grasp_quality(scaled);
      EXPECT_EQ(r.status, ref.status);
      EXPECT_LT(rel(r.signed_distance, ref.signed_distance), 1e-9) << "scale " << s;
    }
  }
}

TEST(QualityMonotonicity, AddingAContactOrRaisingMuNeverLowersEpsilon) {
  std::mt19937_64 rng(13);
  for (int t = 0; t < 10; ++t) {
    auto cs = sphere_grasp(12, 0.03, Vector3d::Zero(), rng);
    QualityOptions o;
    o.com = Vector3d::Zero();
    o.torque_scale = 0.03;  // fixed, so adding a contact does not change L
    double prev = -std::numeric_limits<double>::infinity();
    std::vector<Contact> sub;
    for (const auto& c : cs) {
      sub.push_back(c);
      const QualityResult r = grasp_quality(sub, o);
      ASSERT_NE(r.status, QualityStatus::kFailed);
      EXPECT_GE(r.epsilon, prev - 1e-12);
      EXPECT_GE(r.signed_distance, prev - 1e-12);
      prev = std::max(prev, r.signed_distance);
    }
    double prev_mu = -1.0;
    for (double mu : {0.0, 0.1, 0.3, 0.5, 1.0}) {
      o.mu = mu;
      const QualityResult r = grasp_quality(cs, o);
      EXPECT_GE(r.epsilon, prev_mu - 1e-12);
      prev_mu = r.epsilon;
    }
  }
}

TEST(QualityReference, ExactSolverMatchesQhullOnRandomSets) {
  std::mt19937_64 rng(2024);
  std::uniform_int_distribution<int> nc(2, 9);
  std::uniform_real_distribution<double> mu(0.0, 1.0);
  int compared = 0;
  for (int t = 0; t < 300; ++t) {
    const int n = nc(rng);
    const double scale = std::pow(10.0, std::uniform_real_distribution<double>(-4, 3)(rng));
    auto cs = sphere_grasp(n, scale, Vector3d::Zero(), rng, 0.5);
    QualityOptions o;
    o.mu = (t % 7 == 0) ? 0.0 : mu(rng);
    o.edges = (t % 3 == 0) ? 4 : 8;
    o.planar = (t % 5 == 0);
    if (o.planar)
      for (auto& c : cs) {
        c.p.z() = 0;
        c.n.z() = 0;
        if (c.n.norm() < 1e-3) c.n = Vector3d(1, 0, 0);
      }
    if (t % 11 == 0) cs.push_back(cs.front());  // duplicated contact
    const QualityResult a = grasp_quality(cs, o);
    const QualityResult b = grasp_quality_qhull(cs, o);
    ASSERT_NE(a.status, QualityStatus::kFailed) << a.message;
    ASSERT_NE(b.status, QualityStatus::kFailed) << b.message;
    EXPECT_EQ(a.status, b.status) << "trial " << t;
    EXPECT_EQ(a.force_closure, b.force_closure) << "trial " << t;
    EXPECT_LT(rel(a.signed_distance, b.signed_distance), 1e-9)
        << "trial " << t << ": " << a.signed_distance << " vs " << b.signed_distance;
    if (a.force_closure) {
      EXPECT_LT((a.weakest_direction - b.weakest_direction).norm(), 1e-6) << "trial " << t;
    }
    ++compared;
  }
  EXPECT_EQ(compared, 300);
}

// the weakest direction is what the physics check pushes along: a unit wrench u whose
// support value max_i u.w_i equals epsilon (the boundary is nearest the origin there), and
// the same inputs give bit-identical numbers however many other grasps ran in between
TEST(QualityWeakestDirection, IsWhereTheBoundaryIsNearestAndDeterministic) {
  std::mt19937_64 rng(77);
  QualityOptions o;
  o.mu = 0.5;
  o.edges = 8;
  std::vector<std::vector<Contact>> grasps;
  for (int t = 0; t < 40; ++t) grasps.push_back(sphere_grasp(3 + t % 12, 0.03, Vector3d::Zero(), rng));
  std::vector<QualityResult> first;
  for (const auto& cs : grasps) first.push_back(grasp_quality(cs, o));
  int closures = 0;
  for (std::size_t t = 0; t < grasps.size(); ++t) {
    const QualityResult& r = first[t];
    ASSERT_EQ(r.status, QualityStatus::kOk) << r.message;
    ASSERT_EQ(r.weakest_direction.size(), 6);
    EXPECT_NEAR(r.weakest_direction.norm(), 1.0, 1e-12);
    const GraspWrenches gw = grasp_wrenches(grasps[t], o);
    double h = -std::numeric_limits<double>::infinity();
    for (const auto& w : gw.wrenches) h = std::max(h, r.weakest_direction.dot(w));
    // support value = signed distance (outside: -u points from the hull to the origin)
    EXPECT_NEAR(h, r.signed_distance, 1e-12) << "grasp " << t;
    if (r.force_closure) ++closures;
  }
  EXPECT_GT(closures, 10);
  EXPECT_LT(closures, 40);
  // again in reverse order: bit-identical
  for (std::size_t k = grasps.size(); k-- > 0;) {
    const QualityResult r = grasp_quality(grasps[k], o);
    EXPECT_EQ(r.epsilon, first[k].epsilon) << "grasp " << k;
    EXPECT_EQ(r.signed_distance, first[k].signed_distance) << "grasp " << k;
    for (int i = 0; i < 6; ++i)
      EXPECT_EQ(r.weakest_direction[i], first[k].weakest_direction[i]) << "grasp " << k;
  }
}

TEST(QualityReference, VolumeOnRequestEqualsQhull) {
  std::mt19937_64 rng(17);
  const auto cs = sphere_grasp(6, 0.03, Vector3d::Zero(), rng);
  QualityOptions o;
  EXPECT_FALSE(grasp_quality(cs, o).volume.has_value());
  o.compute_volume = true;
  const QualityResult a = grasp_quality(cs, o);
  const QualityResult b = grasp_quality_qhull(cs, o);
  ASSERT_TRUE(a.volume && b.volume);
  EXPECT_GT(*a.volume, 0.0);
  EXPECT_LT(rel(*a.volume, *b.volume), 1e-12);
}

// the thesis's worked example (Fig. 6.3-6.4): rectangle 3 wide and 2 tall centred on the
// centre of mass, contacts at its corners on the bottom (normal +y) and top (normal -y)
// faces, C1 = (-1.5,-1), C2 = (1.5,-1), C3 = (1.5,1), C4 = (-1.5,1) (the r_1 = (-1.5,-1) of
// the text and the printed torques), mu = tan 30 deg, L = sqrt(1.5^2 + 1) by default
class PlanarThesisExample : public ::testing::Test {
 protected:
  const Contact C1{Vector3d(-1.5, -1, 0), Vector3d(0, 1, 0)};
  const Contact C2{Vector3d(1.5, -1, 0), Vector3d(0, 1, 0)};
  const Contact C3{Vector3d(1.5, 1, 0), Vector3d(0, -1, 0)};
  const Contact C4{Vector3d(-1.5, 1, 0), Vector3d(0, -1, 0)};
  QualityOptions opts() const {
    QualityOptions o;
    o.planar = true;
    o.mu = std::tan(std::numbers::pi / 6);
    return o;
  }
  const double a = 1 / std::sqrt(3.0);  // mu
  const double L = std::sqrt(3.25);
};

TEST_F(PlanarThesisExample, AllFourContacts) {
  // the facets f_x = +-mu bound the hull: epsilon = mu = 0.57735 (caption: 0.5)
  const QualityResult r = grasp_quality({C1, C2, C3, C4}, opts());
  ASSERT_EQ(r.status, QualityStatus::kOk);
  EXPECT_TRUE(r.force_closure);
  EXPECT_NEAR(r.torque_scale, L, 1e-15);
  EXPECT_NEAR(r.epsilon, a, 1e-13);
  EXPECT_NEAR(std::abs(r.weakest_direction(0)), 1.0, 1e-12);
}

TEST_F(PlanarThesisExample, WithoutC1) {
  // nearest facet through C2's two edges and C3's first edge:
  // A = (-a, 1, (1.5-a)/L), B = (a, 1, (1.5+a)/L), C = (a, -1, -(1.5+a)/L)
  const Eigen::Vector3d A(-a, 1, (1.5 - a) / L), B(a, 1, (1.5 + a) / L),
      C(a, -1, -(1.5 + a) / L);
  const Eigen::Vector3d nrm = (B - A).cross(C - A);
  const double expected = std::abs(A.dot(nrm)) / nrm.norm();  // 0.197272...
  const QualityResult r = grasp_quality({C2, C3, C4}, opts());
  ASSERT_EQ(r.status, QualityStatus::kOk);
  EXPECT_TRUE(r.force_closure);
  EXPECT_NEAR(r.epsilon, expected, 1e-13);
  EXPECT_NEAR(r.epsilon, 0.19727, 1e-5);  // caption: 0.22
}

TEST_F(PlanarThesisExample, WithoutC1AndC3) {
  // C2 and C4 only produce counter-clockwise torque >= (1.5 - a)/L: not force closure, the
  // origin is outside the hull at distance (1.5 - a)/L = 0.5118 (caption: 0.04, "origin on
  // the boundary")
  const QualityResult r = grasp_quality({C2, C4}, opts());
  ASSERT_EQ(r.status, QualityStatus::kOk);
  EXPECT_FALSE(r.force_closure);
  EXPECT_EQ(r.epsilon, 0.0);
  EXPECT_NEAR(r.signed_distance, -(1.5 - a) / L, 1e-13);
  EXPECT_NEAR(r.weakest_direction(2), -1.0, 1e-12);
}

TEST_F(PlanarThesisExample, ThesisPrintedWrenchesGiveTheSameValues) {
  // the wrenches printed in the text (forces pointing out of the object, torque f x r) are
  // the mirror image (f -> -f) of the right ones, so the hull distances agree up to the
  // 3-digit rounding of the printed numbers, and still not with the caption
  const double T[8][3] = {{-0.577, -1, -0.512}, {0.577, -1, -1.15}, {-0.577, -1, 1.15},
                          {0.577, -1, 0.512},   {0.577, 1, -0.512}, {-0.577, 1, -1.15},
                          {0.577, 1, 1.15},     {-0.577, 1, 0.512}};
  std::vector<VectorXd> w;
  for (const auto& t : T) w.push_back(Eigen::Vector3d(t[0], t[1], t[2]));
  EXPECT_NEAR(wrench_hull_quality(w).epsilon, 0.57735, 2e-3);
  EXPECT_NEAR(wrench_hull_quality({w.begin() + 2, w.end()}).epsilon, 0.19727, 2e-3);
  const QualityResult c = wrench_hull_quality({w[2], w[3], w[6], w[7]});
  EXPECT_FALSE(c.force_closure);
  EXPECT_NEAR(c.signed_distance, -0.512, 1e-9);
}

TEST(QualityObject, ComAndTorqueScaleFromMesh) {
  const TriangleMesh box = box_mesh(Vector3d(1, 2, 3), Vector3d(3, 3, 7));
  const ObjectReference ref = object_reference(box);
  EXPECT_TRUE(ref.closed);
  EXPECT_TRUE(ref.warnings.empty());
  EXPECT_LT((ref.com - Vector3d(2, 2.5, 5)).norm(), 1e-12);
  EXPECT_NEAR(ref.torque_scale, Vector3d(1, 0.5, 2).norm(), 1e-12);
  // open mesh: area centroid with a warning
  const ObjectReference open = object_reference(box_mesh(Vector3d(0, 0, 0),
                                                         Vector3d(2, 2, 2), true));
  EXPECT_FALSE(open.closed);
  ASSERT_EQ(open.warnings.size(), 1u);
  EXPECT_NE(open.warnings[0].find("open mesh"), std::string::npos);
  EXPECT_LT(open.com.z(), 1.0);  // the missing top face pulls the area centroid down
  // grasp_quality with the object uses them; given values override
  std::mt19937_64 rng(19);
  const auto cs = sphere_grasp(8, 0.5, Vector3d(2, 2.5, 5), rng);
  QualityOptions o;
  const QualityResult r = grasp_quality(cs, o, box);
  EXPECT_LT((r.com - Vector3d(2, 2.5, 5)).norm(), 1e-12);
  EXPECT_NEAR(r.torque_scale, ref.torque_scale, 1e-12);
  o.torque_scale = 0.7;
  EXPECT_EQ(grasp_quality(cs, o, box).torque_scale, 0.7);
}

TEST(QualityInput, BadInputThrowsNamingTheValue) {
  const Contact ok{Vector3d(0.01, 0, 0), Vector3d(-1, 0, 0)};
  auto expect_error = [](auto&& f, const std::string& needle) {
    try {
      f();
      ADD_FAILURE() << "no InputError, expected one mentioning " << needle;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expect_error([&] { grasp_quality({}); }, "contacts");
  expect_error([&] { grasp_quality({ok, {Vector3d(0, 0, 0), Vector3d(0, 0, 0)}}); },
               "contacts[1].n: zero normal");
  expect_error([&] { grasp_quality({{Vector3d(NAN, 0, 0), Vector3d(1, 0, 0)}}); },
               "contacts[0].p: not finite");
  QualityOptions o;
  o.edges = 2;
  expect_error([&] { grasp_quality({ok}, o); }, "edges");
  o = {};
  o.mu = -0.1;
  expect_error([&] { grasp_quality({ok}, o); }, "-0.1");
  o = {};
  o.torque_scale = 0.0;
  expect_error([&] { grasp_quality({ok}, o); }, "torque_scale");
  o = {};
  o.planar = true;
  expect_error([&] { grasp_quality({{Vector3d(0, 0, 0), Vector3d(0, 0.6, 0.8)}}, o); },
               "n.z");
  expect_error([&] { wrench_hull_quality({VectorXd::Zero(4)}); }, "6 numbers");
  expect_error([&] { wrench_hull_quality({VectorXd::Zero(6), VectorXd::Zero(3)}); },
               "wrenches[1]");
  VectorXd bad = VectorXd::Zero(6);
  bad(2) = NAN;
  expect_error([&] { wrench_hull_quality({bad}); }, "wrenches[0][2]");
}

}  // namespace
}  // namespace gs

namespace gs {
namespace {

// two antipodal fingertips on a ball: with point contacts nothing resists a twist about the
// line through them, so the grasp is no force closure; soft fingers resist it, and the larger
// their torsional coefficient, the better the grasp
TEST(QualitySoftFinger, TorsionalFrictionClosesAnAntipodalPinch) {
  std::vector<Contact> c(2);
  c[0].p = Eigen::Vector3d(0.03, 0, 0);
  c[0].n = Eigen::Vector3d(-1, 0, 0);
  c[1].p = Eigen::Vector3d(-0.03, 0, 0);
  c[1].n = Eigen::Vector3d(1, 0, 0);
  QualityOptions o;
  o.mu = 0.6;
  o.com = Eigen::Vector3d::Zero();
  o.torque_scale = 0.03;
  const QualityResult point = grasp_quality(c, o);
  EXPECT_FALSE(point.force_closure);
  o.torsional = 0.002;
  const QualityResult soft = grasp_quality(c, o);
  EXPECT_TRUE(soft.force_closure);
  EXPECT_GT(soft.epsilon, 0.0);
  o.torsional = 0.004;
  EXPECT_GT(grasp_quality(c, o).epsilon, soft.epsilon);
  o.torsional = -1.0;
  EXPECT_THROW(grasp_quality(c, o), InputError);
}

}  // namespace
}  // namespace gs
