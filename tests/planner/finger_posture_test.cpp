// tests of planner/include/graspsim/planner/finger_posture.h
#include <graspsim/planner/error.h>
#include <graspsim/planner/finger_posture.h>
#include <graspsim/planner/mesh_distance.h>
#include <graspsim/planner/mesh_primitives.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace gs {
namespace {

const HandModel& right_hand() {
  static const HandModel m = load_hand_model(HandSide::kRight);
  return m;
}
const HandModel& left_hand() {
  static const HandModel m = load_hand_model(HandSide::kLeft);
  return m;
}

Eigen::VectorXd random_posture(const HandModel& m, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Eigen::VectorXd q(m.num_joints());
  for (int i = 0; i < m.num_joints(); ++i)
    q[i] = m.tree.joints[i].lower + u(rng) * (m.tree.joints[i].upper - m.tree.joints[i].lower);
  return q;
}

// fingertip positions in W for posture q of a hand at X_WH
Eigen::Vector3d tip_at(const HandModel& m, const Eigen::VectorXd& q, const Eigen::Isometry3d& X_WH, Finger f) {
  KinematicState st;
  forward_kinematics(m.tree, q, &st);
  const HandFingertip& t = m.fingertips[static_cast<int>(f)];
  return X_WH * point_position(st, t.link, t.p_L);
}

std::vector<FingertipTarget> all_tips(const HandModel& m, const Eigen::VectorXd& q,
                                      const Eigen::Isometry3d& X_WH, int hand = 0) {
  std::vector<FingertipTarget> t;
  for (int f = 0; f < kNumFingers; ++f)
    t.push_back({hand, static_cast<Finger>(f), tip_at(m, q, X_WH, static_cast<Finger>(f))});
  return t;
}

PostureHand ph(const HandModel* m, const Eigen::Isometry3d& X_WH = Eigen::Isometry3d::Identity()) {
  PostureHand h;
  h.model = m;
  h.X_WH = X_WH;
  return h;
}

Eigen::Isometry3d some_pose() {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.2, 1, 0.3).normalized()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(0.3, -0.1, 0.9);
  return X;
}

TEST(FingerPosture, ReachesTargetsFromRandomPosturesWithinLimits) {
  const HandModel& m = right_hand();
  const FingerWorkspace ws = build_finger_workspace(m);
  std::mt19937_64 rng(7);
  const Eigen::Isometry3d X_WH = some_pose();
  int solved = 0;
  const int trials = 20;
  for (int i = 0; i < trials; ++i) {
    const Eigen::VectorXd q_true = random_posture(m, rng);
    PostureHand h = ph(&m, X_WH);
    h.workspace = &ws;
    const FingerPostureResult r = predict_finger_posture({h}, all_tips(m, q_true, X_WH));
    if (r.status != FingerPostureStatus::kSolved) continue;
    ++solved;
    EXPECT_LE(r.max_residual, 1e-4);
    EXPECT_EQ(m.first_limit_violation(r.q[0], 1e-7), -1);
    for (const FingertipResult& t : r.tips) EXPECT_LE(t.residual, 1e-4);
  }
  // the benchmark measures the share over 1000 sets; here every one of 20 must work
  EXPECT_EQ(solved, trials);
}

TEST(FingerPosture, LocalSolverResultIsCertifiedAndMatchesIpopt) {
  const HandModel& m = right_hand();
  const FingerWorkspace ws = build_finger_workspace(m);
  std::mt19937_64 rng(11);
  const Eigen::Isometry3d X_WH = some_pose();
  FingerPostureOptions ipopt_only;
  ipopt_only.local_solver = false;
  int local = 0;
  for (int i = 0; i < 10; ++i) {
    const auto targets = all_tips(m, random_posture(m, rng), X_WH);
    PostureHand h = ph(&m, X_WH);
    h.workspace = &ws;
    const FingerPostureResult r = predict_finger_posture({h}, targets);
    ASSERT_EQ(r.status, FingerPostureStatus::kSolved);
    if (!r.local_solver_used) continue;
    ++local;
    // the point is a certified local optimum of the phase-1 problem
    FingerPostureNlp nlp({h}, targets, {}, 1);
    KktTolerances tol;
    tol.constraint = 1e-7;
    const KktReport k = check_kkt(nlp, r.q[0], tol);
    EXPECT_TRUE(k.certified) << k.reason;
    // and the same optimum that Ipopt finds from the same start
    const FingerPostureResult ri = predict_finger_posture({h}, targets, ipopt_only);
    ASSERT_EQ(ri.status, FingerPostureStatus::kSolved);
    EXPECT_FALSE(ri.local_solver_used);
    EXPECT_NEAR(r.objective, ri.objective, 1e-5);
    EXPECT_LE((r.q[0] - ri.q[0]).lpNorm<Eigen::Infinity>(), 1e-3);
  }
  EXPECT_GE(local, 8);
}

TEST(FingerPosture, NeutralTargetsGiveTheNeutralPosture) {
  const HandModel& m = right_hand();
  const Eigen::Isometry3d X_WH = some_pose();
  PostureHand h = ph(&m, X_WH);
  h.q_start = m.posture("flat");  // start away from neutral: the objective brings it back
  const FingerPostureResult r = predict_finger_posture({h}, all_tips(m, m.neutral(), X_WH));
  ASSERT_EQ(r.status, FingerPostureStatus::kSolved) << finger_posture_status_name(r.status);
  EXPECT_LT((r.q[0] - m.neutral()).cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_LT(r.objective, 1e-8);
}

TEST(FingerPosture, SubsetOfFingertipsLeavesTheOthersNeutral) {
  const HandModel& m = right_hand();
  std::mt19937_64 rng(3);
  const Eigen::VectorXd q_true = random_posture(m, rng);
  const auto all = all_tips(m, q_true, Eigen::Isometry3d::Identity());
  const FingerPostureResult r =
      predict_finger_posture({ph(&m)}, {all[0], all[2]});  // thumb and middle
  ASSERT_EQ(r.status, FingerPostureStatus::kSolved);
  for (int i = 0; i < m.num_joints(); ++i) {
    const Finger f = m.joint_finger[i];
    if (f != Finger::kThumb && f != Finger::kMiddle) {
      EXPECT_NEAR(r.q[0][i], m.neutral()[i], 1e-5) << i;
    }
  }
}

TEST(FingerPosture, BothHandsFiftyVariables) {
  const HandModel& rm = right_hand();
  const HandModel& lm = left_hand();
  std::mt19937_64 rng(11);
  Eigen::Isometry3d X_WR = some_pose();
  Eigen::Isometry3d X_WL = Eigen::Isometry3d::Identity();
  X_WL.translation() = Eigen::Vector3d(0.3, 0.3, 0.9);
  const Eigen::VectorXd qr = random_posture(rm, rng), ql = random_posture(lm, rng);
  auto targets = all_tips(rm, qr, X_WR, 0);
  for (const FingertipTarget& t : all_tips(lm, ql, X_WL, 1)) targets.push_back(t);
  const FingerPostureResult r = predict_finger_posture({ph(&rm, X_WR), ph(&lm, X_WL)}, targets);
  ASSERT_EQ(r.status, FingerPostureStatus::kSolved);
  ASSERT_EQ(r.q.size(), 2u);
  EXPECT_LE(r.max_residual, 1e-4);
  EXPECT_EQ(lm.first_limit_violation(r.q[1], 1e-7), -1);
}

// finite differences of the problem's derivatives at a posture inside the limits
void check_derivatives(FingerPostureNlp& nlp, const Eigen::VectorXd& x, std::mt19937_64& rng) {
  const int n = nlp.num_variables(), m = nlp.num_constraints();
  const double h = 1e-6;
  nlp.set_point(x);
  Eigen::VectorXd grad(n);
  nlp.objective_gradient(grad);
  const auto js = nlp.jacobian_structure();
  Eigen::VectorXd jv(static_cast<Eigen::Index>(js.size()));
  nlp.jacobian_values(jv);
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(m, n);
  for (size_t k = 0; k < js.size(); ++k) J(js[k].first, js[k].second) += jv[static_cast<Eigen::Index>(k)];
  std::normal_distribution<double> nd(0.0, 1.0);
  Eigen::VectorXd lambda(m);
  for (int i = 0; i < m; ++i) lambda[i] = nd(rng);
  const double sigma = 0.7;
  const auto hs = nlp.hessian_structure();
  Eigen::VectorXd hv(static_cast<Eigen::Index>(hs.size()));
  nlp.hessian_values(sigma, lambda, hv);
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n);
  for (size_t k = 0; k < hs.size(); ++k) {
    H(hs[k].first, hs[k].second) = hv[static_cast<Eigen::Index>(k)];
    H(hs[k].second, hs[k].first) = hv[static_cast<Eigen::Index>(k)];
  }
  // gradient of the Lagrangian at x, computed from the analytic first derivatives
  auto lagrangian_grad = [&](const Eigen::VectorXd& xx) {
    nlp.set_point(xx);
    Eigen::VectorXd g(n);
    nlp.objective_gradient(g);
    Eigen::VectorXd v(static_cast<Eigen::Index>(js.size()));
    nlp.jacobian_values(v);
    Eigen::VectorXd out = sigma * g;
    for (size_t k = 0; k < js.size(); ++k) out[js[k].second] += lambda[js[k].first] * v[static_cast<Eigen::Index>(k)];
    return out;
  };
  for (int j = 0; j < n; ++j) {
    Eigen::VectorXd xp = x, xm = x;
    xp[j] += h;
    xm[j] -= h;
    nlp.set_point(xp);
    const double fp = nlp.objective();
    Eigen::VectorXd gp(m);
    nlp.constraints(gp);
    nlp.set_point(xm);
    const double fm = nlp.objective();
    Eigen::VectorXd gm(m);
    nlp.constraints(gm);
    EXPECT_NEAR(grad[j], (fp - fm) / (2 * h), 1e-5 * std::max(1.0, std::abs(grad[j]))) << "grad " << j;
    for (int i = 0; i < m; ++i)
      EXPECT_NEAR(J(i, j), (gp[i] - gm[i]) / (2 * h), 1e-6) << "jac " << i << "," << j;
    const Eigen::VectorXd Hcol = (lagrangian_grad(xp) - lagrangian_grad(xm)) / (2 * h);
    for (int i = 0; i < n; ++i)
      EXPECT_NEAR(H(i, j), Hcol[i], 1e-4 * std::max(1.0, std::abs(Hcol[i]))) << "hess " << i << "," << j;
  }
}

TEST(FingerPosture, DerivativesMatchFiniteDifferences) {
  const HandModel& m = right_hand();
  std::mt19937_64 rng(5);
  const Eigen::Isometry3d X_WH = some_pose();
  const auto targets = all_tips(m, random_posture(m, rng), X_WH);
  FingerPostureOptions o;
  o.coupling = true;
  for (int phase : {1, 2}) {
    FingerPostureNlp nlp({ph(&m, X_WH)}, targets, o, phase);
    EXPECT_EQ(nlp.num_variables(), 25);
    EXPECT_EQ(nlp.num_constraints(), (phase == 1 ? 15 : 0) + 4);
    check_derivatives(nlp, random_posture(m, rng), rng);
  }
}

TEST(FingerPosture, UnreachableTargetGivesInfeasibleWithMinimalViolation) {
  const HandModel& m = right_hand();
  const FingerWorkspace ws = build_finger_workspace(m);
  // the index fingertip 3 cm further out than the fully extended finger; the thumb reachable
  const auto neutral = all_tips(m, m.neutral(), Eigen::Isometry3d::Identity());
  const Eigen::Vector3d far = tip_at(m, m.posture("flat"), Eigen::Isometry3d::Identity(), Finger::kIndex) +
                              Eigen::Vector3d(0.03, 0, 0);
  std::vector<FingertipTarget> targets = {neutral[0], {0, Finger::kIndex, far}};
  FingerPostureOptions o;
  o.workspace_check = false;
  PostureHand h = ph(&m);
  h.workspace = &ws;
  const FingerPostureResult r = predict_finger_posture({h}, targets, o);
  ASSERT_EQ(r.status, FingerPostureStatus::kInfeasible) << finger_posture_status_name(r.status);
  EXPECT_LE(r.tips[0].residual, 1e-4);  // the thumb still reaches its target
  // the index residual is the distance from the target to the index finger's reachable set
  const double best = finger_reach_distance(m, ws, Finger::kIndex, far);
  EXPECT_GT(best, 0.02);
  EXPECT_NEAR(r.tips[1].residual, best, 2e-4);
  EXPECT_EQ(m.first_limit_violation(r.q[0], 1e-7), -1);
}

TEST(FingerPosture, WorkspaceCheckReportsHowFarOutside) {
  const HandModel& m = right_hand();
  const FingerWorkspace ws = build_finger_workspace(m);
  const Eigen::Vector3d tip_flat = tip_at(m, m.posture("flat"), Eigen::Isometry3d::Identity(), Finger::kMiddle);
  const auto neutral = all_tips(m, m.neutral(), Eigen::Isometry3d::Identity());
  for (double out_by : {0.005, 0.08}) {
    std::vector<FingertipTarget> targets = {neutral[1], {0, Finger::kMiddle, tip_flat + Eigen::Vector3d(out_by, 0, 0)}};
    PostureHand h = ph(&m);
    h.workspace = &ws;
    const FingerPostureResult r = predict_finger_posture({h}, targets);
    ASSERT_EQ(r.status, FingerPostureStatus::kOutsideWorkspace) << out_by;
    EXPECT_FALSE(r.tips[0].outside_workspace);
    EXPECT_TRUE(r.tips[1].outside_workspace);
    // the flat fingertip is reachable, so the distance to the reachable set is at most out_by;
    // abduction and DIP hyperextension bring the tip somewhat closer
    EXPECT_LE(r.tips[1].outside_by, out_by + 1e-9);
    EXPECT_GT(r.tips[1].outside_by, 0.5 * out_by);
    // no contorted hand: the start posture is returned
    EXPECT_LT((r.q[0] - m.neutral()).norm(), 1e-12);
  }
}

TEST(FingerPosture, CouplingHoldsWhenOn) {
  const HandModel& m = right_hand();
  std::mt19937_64 rng(9);
  // targets from a coupled random posture are reachable with coupling on
  Eigen::VectorXd q_true = random_posture(m, rng);
  for (const char* f : {"index", "middle", "ring", "little"}) {
    const int pip = m.joint_index(std::string(f) + "_pip_flexion");
    const int dip = m.joint_index(std::string(f) + "_dip_flexion");
    q_true[dip] = 2.0 / 3.0 * q_true[pip];
  }
  FingerPostureOptions o;
  o.coupling = true;
  const FingerPostureResult r = predict_finger_posture({ph(&m)}, all_tips(m, q_true, Eigen::Isometry3d::Identity()), o);
  ASSERT_EQ(r.status, FingerPostureStatus::kSolved);
  EXPECT_LE(r.max_coupling_error, 1e-6);
  for (const char* f : {"index", "middle", "ring", "little"}) {
    const double pip = r.q[0][m.joint_index(std::string(f) + "_pip_flexion")];
    const double dip = r.q[0][m.joint_index(std::string(f) + "_dip_flexion")];
    EXPECT_NEAR(dip, 2.0 / 3.0 * pip, 1e-6) << f;
  }
  // without coupling the same targets are reached with a different DIP in general
  o.coupling = false;
  const FingerPostureResult free = predict_finger_posture({ph(&m)}, all_tips(m, q_true, Eigen::Isometry3d::Identity()), o);
  EXPECT_EQ(free.status, FingerPostureStatus::kSolved);
}

// clearance (signed distance - radius) of every sensor sphere of the hand at q
std::vector<double> sensor_clearances(const HandModel& m, const Eigen::VectorXd& q, const MeshDistance& d) {
  KinematicState st;
  forward_kinematics(m.tree, q, &st);
  std::vector<double> out;
  for (const HandSensor& s : m.sensors) out.push_back(d.query(point_position(st, s.link, s.p_L)).signed_distance - s.radius);
  return out;
}

TEST(FingerPosture, CollisionAvoidanceKeepsSensorsOutsideTheObject) {
  const HandModel& m = right_hand();
  // a table under the hand: its top 5 mm below the neutral index fingertip; the index tip is
  // asked to touch the table right below where it is. the more flexed neutral middle, ring and
  // little fingers reach below the top and would sink in.
  KinematicState st;
  forward_kinematics(m.tree, m.neutral(), &st);
  const HandFingertip& it = m.fingertips[static_cast<int>(Finger::kIndex)];
  const Eigen::Vector3d tip = point_position(st, it.link, it.p_L);
  const double top = tip.z() - 0.005;
  TriangleMesh table = make_box(Eigen::Vector3d(0.4, 0.4, 0.1));
  for (auto& v : table.vertices) v += Eigen::Vector3d(tip.x(), tip.y(), top - 0.05);
  const MeshDistance dist(table);
  const FingertipTarget target{0, Finger::kIndex, Eigen::Vector3d(tip.x(), tip.y(), top)};

  FingerPostureOptions plain;
  const FingerPostureResult r0 = predict_finger_posture({ph(&m)}, {target}, plain);
  ASSERT_EQ(r0.status, FingerPostureStatus::kSolved);
  double worst0 = 1.0;
  for (double c : sensor_clearances(m, r0.q[0], dist)) worst0 = std::min(worst0, c);
  EXPECT_LT(worst0, -0.002) << "without avoidance some sensor sphere is inside the table";

  FingerPostureOptions o;
  o.obstacle = &dist;
  const FingerPostureResult r = predict_finger_posture({ph(&m)}, {target}, o);
  // the sensor spheres are a little larger than the finger capsules: here the index DIP sensor
  // and the tip's pad orientation conflict by about a millimetre, so the posture is the minimal
  // violation; the fingertip touches the table without sinking in
  ASSERT_TRUE(r.status == FingerPostureStatus::kSolved || r.status == FingerPostureStatus::kInfeasible)
      << finger_posture_status_name(r.status);
  EXPECT_LE(r.max_residual, 2e-3);
  EXPECT_GE(dist.query(r.tips[0].reached_W).signed_distance, -1e-4);
  EXPECT_GE(r.min_clearance, -1e-5);
  // every sensor outside; the targeted fingertip's own sensor is allowed its shrunk radius
  const std::vector<double> c = sensor_clearances(m, r.q[0], dist);
  for (size_t i = 0; i < m.sensors.size(); ++i) {
    const HandSensor& s = m.sensors[i];
    if (s.link == it.link) {
      EXPECT_GE(c[i] + s.radius, o.tip_sensor_shrink * (s.p_L - it.p_L).norm() - 1e-5) << s.name;
    } else {
      EXPECT_GE(c[i], -1e-5) << s.name;
    }
  }

  // collision spheres inscribed in the finger capsules: smaller spheres only relax the
  // constraints, so the targets are reached at least as closely, and the (smaller) spheres stay
  // outside the table
  FingerPostureOptions oc = o;
  oc.sensors_inside_capsules = true;
  const FingerPostureResult rc = predict_finger_posture({ph(&m)}, {target}, oc);
  ASSERT_TRUE(rc.status == FingerPostureStatus::kSolved || rc.status == FingerPostureStatus::kInfeasible)
      << finger_posture_status_name(rc.status);
  EXPECT_LE(rc.max_residual, r.max_residual + 1e-5);
  EXPECT_GE(rc.min_clearance, -1e-5);
  EXPECT_GE(dist.query(rc.tips[0].reached_W).signed_distance, -1e-4);
}

TEST(FingerPosture, BadInputThrows) {
  const HandModel& m = right_hand();
  const auto t = all_tips(m, m.neutral(), Eigen::Isometry3d::Identity());
  EXPECT_THROW(predict_finger_posture({}, t), InputError);
  EXPECT_THROW(predict_finger_posture({ph(nullptr)}, t), InputError);
  EXPECT_THROW(predict_finger_posture({ph(&m)}, {FingertipTarget{1, Finger::kIndex, {0, 0, 0}}}), InputError);
  EXPECT_THROW(predict_finger_posture({ph(&m)}, {t[1], t[1]}), InputError);
  PostureHand bad = ph(&m);
  bad.q_start = Eigen::VectorXd::Constant(25, 3.0);
  EXPECT_THROW(predict_finger_posture({bad}, t), InputError);
  bad.q_start.resize(0);
  bad.weights = Eigen::VectorXd::Zero(25);
  EXPECT_THROW(predict_finger_posture({bad}, t), InputError);
  FingerPostureOptions o;
  o.tolerance = -1;
  EXPECT_THROW(predict_finger_posture({ph(&m)}, t, o), InputError);
}

}  // namespace
}  // namespace gs
