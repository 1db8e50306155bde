// finger_posture.h: fingertip posture prediction with Ipopt (the problem, its analytic
// derivatives, the workspaces and the driver)
#include <graspsim/planner/error.h>
#include <graspsim/planner/finger_posture.h>
#include <graspsim/planner/mesh_distance.h>
#include <graspsim/planner/units.h>
#include <graspsim/planner/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <numbers>
#include <set>
#include <sstream>

namespace gs {

// ---------------------------------------------------------------------------------------------
// second derivatives of forward kinematics

namespace {

// ancestors of link (link first, base-most last)
std::vector<int> chain_of(const KinematicTree& tree, int link) {
  std::vector<int> c;
  for (int k = link; k >= 0; k = tree.joints[k].parent) c.push_back(k);
  return c;
}

// shared body of the point and direction Hessians: d_b = dv/dq_b for every chain joint b (v a
// point offset p - o_b or a direction), then H_ab += s_a w . (z_a x d_b) for a proximal of b
template <class DerivB>
void add_chain_hessian(const KinematicTree& tree, const KinematicState& state, int link,
                       const Eigen::Vector3d& w, DerivB&& deriv_b, Eigen::MatrixXd* H) {
  const std::vector<int> c = chain_of(tree, link);
  for (size_t jb = 0; jb < c.size(); ++jb) {
    const int b = c[jb];
    const Eigen::Vector3d d_b = deriv_b(b);
    // a runs from b itself up to the base (indices jb..end of the chain)
    for (size_t ja = jb; ja < c.size(); ++ja) {
      const int a = c[ja];
      const Eigen::Vector3d z_a = state.X_BJ[a].linear().col(2);
      const double v = tree.joints[a].sign * w.dot(z_a.cross(d_b));
      (*H)(a, b) += v;
      if (a != b) (*H)(b, a) += v;
    }
  }
}

}  // namespace

void add_point_hessian(const KinematicTree& tree, const KinematicState& state, int link,
                       const Eigen::Vector3d& p_L, const Eigen::Vector3d& w, Eigen::MatrixXd* H) {
  if (link < 0) return;
  const Eigen::Vector3d p = state.X_BL[link] * p_L;
  add_chain_hessian(tree, state, link, w, [&](int b) -> Eigen::Vector3d {
    const Eigen::Vector3d z = state.X_BJ[b].linear().col(2);
    return tree.joints[b].sign * z.cross(p - state.X_BJ[b].translation());
  }, H);
}

Eigen::Matrix3Xd direction_jacobian(const KinematicTree& tree, const KinematicState& state,
                                    int link, const Eigen::Vector3d& v_L) {
  Eigen::Matrix3Xd J = Eigen::Matrix3Xd::Zero(3, tree.num_joints());
  if (link < 0) return J;
  const Eigen::Vector3d v = state.X_BL[link].linear() * v_L;
  for (int k = link; k >= 0; k = tree.joints[k].parent)
    J.col(k) = tree.joints[k].sign * state.X_BJ[k].linear().col(2).cross(v);
  return J;
}

void add_direction_hessian(const KinematicTree& tree, const KinematicState& state, int link,
                           const Eigen::Vector3d& v_L, const Eigen::Vector3d& w, Eigen::MatrixXd* H) {
  if (link < 0) return;
  const Eigen::Vector3d v = state.X_BL[link].linear() * v_L;
  add_chain_hessian(tree, state, link, w, [&](int b) -> Eigen::Vector3d {
    return tree.joints[b].sign * state.X_BJ[b].linear().col(2).cross(v);
  }, H);
}

// ---------------------------------------------------------------------------------------------
// workspaces

namespace {

// the finger's chain as a tree of its own (first joint on the hand frame H)
KinematicTree finger_subtree(const HandModel& model, const std::vector<int>& joints) {
  KinematicTree t;
  for (size_t i = 0; i < joints.size(); ++i) {
    KinematicJoint j = model.tree.joints[joints[i]];
    GS_CHECK(i == 0 ? j.parent < 0 : j.parent == joints[i - 1]);
    j.parent = static_cast<int>(i) - 1;
    t.joints.push_back(j);
  }
  return t;
}

int local_index(const std::vector<int>& joints, int model_joint) {
  for (size_t i = 0; i < joints.size(); ++i)
    if (joints[i] == model_joint) return static_cast<int>(i);
  return -1;
}

// min |tip(q) - p|^2 over one finger's joints within their limits
class ReachNlp : public NlpProblem {
 public:
  ReachNlp(const KinematicTree& tree, int tip_link, const Eigen::Vector3d& tip_L,
           const Eigen::Vector3d& p)
      : tree_(tree), link_(tip_link), tip_L_(tip_L), p_(p), n_(tree.num_joints()) {
    for (int r = 0; r < n_; ++r)
      for (int c = 0; c <= r; ++c) hess_.emplace_back(r, c);
  }
  int num_variables() const override { return n_; }
  int num_constraints() const override { return 0; }
  void bounds(Eigen::Ref<Eigen::VectorXd> x_l, Eigen::Ref<Eigen::VectorXd> x_u,
              Eigen::Ref<Eigen::VectorXd>, Eigen::Ref<Eigen::VectorXd>) const override {
    for (int i = 0; i < n_; ++i) {
      x_l[i] = tree_.joints[i].lower;
      x_u[i] = tree_.joints[i].upper;
    }
  }
  void set_point(const Eigen::Ref<const Eigen::VectorXd>& x) override {
    forward_kinematics(tree_, x, &state_);
    r_ = point_position(state_, link_, tip_L_) - p_;
  }
  // scaled by 1e4 (cm^2) for conditioning
  double objective() override { return kScale * r_.squaredNorm(); }
  void objective_gradient(Eigen::Ref<Eigen::VectorXd> g) override {
    g = 2.0 * kScale * point_jacobian(tree_, state_, link_, tip_L_).transpose() * r_;
  }
  void constraints(Eigen::Ref<Eigen::VectorXd>) override {}
  std::vector<std::pair<int, int>> jacobian_structure() const override { return {}; }
  void jacobian_values(Eigen::Ref<Eigen::VectorXd>) override {}
  bool has_hessian() const override { return true; }
  std::vector<std::pair<int, int>> hessian_structure() const override { return hess_; }
  void hessian_values(double sigma, const Eigen::Ref<const Eigen::VectorXd>&,
                      Eigen::Ref<Eigen::VectorXd> values) override {
    const Eigen::Matrix3Xd J = point_jacobian(tree_, state_, link_, tip_L_);
    Eigen::MatrixXd H = J.transpose() * J;
    add_point_hessian(tree_, state_, link_, tip_L_, r_, &H);
    H *= 2.0 * kScale * sigma;
    for (size_t k = 0; k < hess_.size(); ++k) values[static_cast<Eigen::Index>(k)] = H(hess_[k].first, hess_[k].second);
  }
  double distance() const { return r_.norm(); }

 private:
  static constexpr double kScale = 1e4;
  const KinematicTree& tree_;
  int link_;
  Eigen::Vector3d tip_L_, p_;
  int n_;
  std::vector<std::pair<int, int>> hess_;
  KinematicState state_;
  Eigen::Vector3d r_ = Eigen::Vector3d::Zero();
};

}  // namespace

FingerWorkspace build_finger_workspace(const HandModel& model) {
  FingerWorkspace ws;
  for (int f = 0; f < kNumFingers; ++f) {
    FingerReach& fr = ws.fingers[f];
    for (int i = 0; i < model.num_joints(); ++i)
      if (static_cast<int>(model.joint_finger[i]) == f) fr.joints.push_back(i);
    GS_CHECK(!fr.joints.empty());
    const KinematicTree t = finger_subtree(model, fr.joints);
    const int k = t.num_joints();
    const int tip = local_index(fr.joints, model.fingertips[f].link);
    GS_CHECK(tip >= 0);
    const Eigen::Vector3d tip_L = model.fingertips[f].p_L;
    // grid points per joint so that the grid has about 4000 nodes (8^4, 5^5, 4^6)
    const int per = std::max(2, static_cast<int>(std::floor(std::pow(4100.0, 1.0 / k))));
    int total = 1;
    for (int i = 0; i < k; ++i) total *= per;
    KinematicState st;
    Eigen::VectorXd q(k);
    fr.base_H = t.joints[0].X_PJ.translation();
    for (int idx = 0; idx < total; ++idx) {
      int rest = idx;
      for (int i = 0; i < k; ++i) {
        const int g = rest % per;
        rest /= per;
        const KinematicJoint& j = t.joints[i];
        q[i] = j.lower + (j.upper - j.lower) * g / (per - 1);
      }
      forward_kinematics(t, q, &st);
      const Eigen::Vector3d p = point_position(st, tip, tip_L);
      fr.samples_H.push_back(p);
      fr.sample_q.push_back(q);
      fr.max_reach = std::max(fr.max_reach, (p - fr.base_H).norm());
    }
    // gap bound: |p(q) - p(q')| <= sum_j R_j |q_j - q'_j| with R_j >= the largest distance of
    // the tip from axis j (the summed lengths distal of joint j), and |q_j - q'_j| <= step/2
    double gap = 0.0;
    for (int i = 0; i < k; ++i) {
      double R = tip_L.norm();
      for (int l = i; l < k; ++l) {
        R += std::hypot(t.joints[l].dh.a, t.joints[l].dh.d);
        if (l > i) R += t.joints[l].X_PJ.translation().norm();
      }
      gap += R * (t.joints[i].upper - t.joints[i].lower) / (per - 1) / 2.0;
    }
    fr.sample_gap = gap;
  }
  return ws;
}

double finger_reach_distance(const HandModel& model, const FingerWorkspace& ws, Finger finger,
                             const Eigen::Vector3d& p_H, Eigen::VectorXd* q_finger) {
  const int f = static_cast<int>(finger);
  const FingerReach& fr = ws.fingers[f];
  GS_CHECK(!fr.samples_H.empty());
  // the three nearest samples as starts
  std::vector<std::pair<double, int>> near;
  for (size_t i = 0; i < fr.samples_H.size(); ++i)
    near.emplace_back((fr.samples_H[i] - p_H).squaredNorm(), static_cast<int>(i));
  const size_t starts = std::min<size_t>(3, near.size());
  std::partial_sort(near.begin(), near.begin() + static_cast<long>(starts), near.end());
  const KinematicTree t = finger_subtree(model, fr.joints);
  const int tip = local_index(fr.joints, model.fingertips[f].link);
  double best = std::sqrt(near[0].first);
  Eigen::VectorXd best_q = fr.sample_q[near[0].second];
  NlpOptions o;
  o.tolerance = 1e-10;
  o.max_iterations = 100;
  for (size_t s = 0; s < starts && best > 1e-6; ++s) {
    ReachNlp nlp(t, tip, model.fingertips[f].p_L, p_H);
    const NlpResult r = solve_nlp(nlp, fr.sample_q[near[s].second], o);
    nlp.set_point(r.x);
    if (nlp.distance() < best) {
      best = nlp.distance();
      best_q = r.x;
    }
  }
  if (q_finger) *q_finger = best_q;
  return best <= 1e-6 ? 0.0 : best;
}

// ---------------------------------------------------------------------------------------------
// the Ipopt problem

FingerPostureNlp::FingerPostureNlp(const std::vector<PostureHand>& hands,
                                   const std::vector<FingertipTarget>& targets,
                                   const FingerPostureOptions& options, int phase)
    : hands_(hands), targets_(targets), options_(options), phase_(phase) {
  GS_CHECK(phase == 1 || phase == 2);
  // merged tree in W: every hand's root joints are placed by X_WH
  std::vector<int> offset;
  for (const PostureHand& h : hands_) {
    GS_CHECK(h.model != nullptr);
    const int off = tree_.num_joints();
    offset.push_back(off);
    for (const KinematicJoint& j0 : h.model->tree.joints) {
      KinematicJoint j = j0;
      if (j.parent < 0) j.X_PJ = h.X_WH * j.X_PJ;
      else j.parent += off;
      tree_.joints.push_back(j);
    }
  }
  n_ = tree_.num_joints();
  qN_.resize(n_);
  w_.resize(n_);
  lower_.resize(n_);
  upper_.resize(n_);
  for (size_t h = 0; h < hands_.size(); ++h) {
    const HandModel& m = *hands_[h].model;
    const int off = offset[h];
    qN_.segment(off, m.num_joints()) = m.neutral();
    w_.segment(off, m.num_joints()) =
        hands_[h].weights.size() ? hands_[h].weights : Eigen::VectorXd::Ones(m.num_joints());
    lower_.segment(off, m.num_joints()) = m.lower();
    upper_.segment(off, m.num_joints()) = m.upper();
  }
  for (const FingertipTarget& t : targets_) {
    const HandFingertip& ft = hands_[t.hand].model->fingertips[static_cast<int>(t.finger)];
    tip_link_.push_back(offset[t.hand] + ft.link);
    tip_p_L_.push_back(ft.p_L);
    chain_.push_back(chain_of(tree_, tip_link_.back()));
  }
  // coupling: DIP = r PIP for fingers 2-5 of every hand (found by anatomical label)
  if (options_.coupling) {
    for (size_t h = 0; h < hands_.size(); ++h) {
      const HandModel& m = *hands_[h].model;
      for (const char* f : {"index", "middle", "ring", "little"}) {
        const int pip = m.joint_index(std::string(f) + "_pip_flexion");
        const int dip = m.joint_index(std::string(f) + "_dip_flexion");
        GS_CHECK(pip >= 0 && dip >= 0);
        coupling_.emplace_back(offset[h] + pip, offset[h] + dip);
      }
    }
  }
  // sensors on moving links become constraint rows; palm sensors cannot move and are only
  // reported (sensor_clearances)
  if (options_.obstacle != nullptr) {
    X_OW_ = options_.X_WO.inverse();
    for (size_t h = 0; h < hands_.size(); ++h) {
      const HandModel& m = *hands_[h].model;
      for (const HandSensor& s : m.sensors) {
        Sensor sn{s.link < 0 ? -1 : offset[h] + s.link, static_cast<int>(h), s.p_L, s.radius};
        if (s.link < 0) sn.p_L = hands_[h].X_WH * s.p_L;  // palm: stored in W
        // the sphere inscribed in the link's capsule at the sensor centre: the sensor spheres
        // are up to 3.5 mm (fingertips) and 9 mm (thumb metacarpal) larger than the finger, so
        // keeping them outside the object would keep the finger off a surface it can touch
        if (options_.sensors_inside_capsules && s.link >= 0) {
          double inscribed = -1.0;
          for (const HandCapsule& c : m.capsules) {
            if (c.link != s.link) continue;
            const Eigen::Vector3d ab = c.p1_L - c.p0_L;
            const double t = ab.squaredNorm() > 0 ? std::clamp((s.p_L - c.p0_L).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
            inscribed = std::max(inscribed, c.radius - (s.p_L - (c.p0_L + t * ab)).norm());
          }
          if (inscribed > 0) sn.radius = std::min(sn.radius, inscribed);
        }
        // a targeted fingertip's own sensor shrinks to pass near the fingertip point
        for (size_t k = 0; k < targets_.size(); ++k)
          if (targets_[k].hand == static_cast<int>(h) && sn.link == tip_link_[k])
            sn.radius = std::min(sn.radius, options_.tip_sensor_shrink * (s.p_L - tip_p_L_[k]).norm());
        sensors_.push_back(sn);
      }
    }
  }
  // rows: targets (phase 1 only), coupling, moving sensors
  int row = 0;
  row_targets_ = row;
  if (phase_ == 1) row += 3 * static_cast<int>(targets_.size());
  row_coupling_ = row;
  row += static_cast<int>(coupling_.size());
  row_sensors_ = row;
  for (const Sensor& s : sensors_) {
    sensor_chain_.push_back(s.link < 0 ? std::vector<int>{} : chain_of(tree_, s.link));
    if (s.link >= 0) ++row;
  }
  m_ = row;

  // Jacobian structure
  if (phase_ == 1)
    for (size_t k = 0; k < targets_.size(); ++k)
      for (int c = 0; c < 3; ++c)
        for (int j : chain_[k]) jac_.emplace_back(row_targets_ + 3 * static_cast<int>(k) + c, j);
  for (size_t i = 0; i < coupling_.size(); ++i) {
    jac_.emplace_back(row_coupling_ + static_cast<int>(i), coupling_[i].first);
    jac_.emplace_back(row_coupling_ + static_cast<int>(i), coupling_[i].second);
  }
  row = row_sensors_;
  for (size_t s = 0; s < sensors_.size(); ++s) {
    if (sensors_[s].link < 0) continue;
    for (int j : sensor_chain_[s]) jac_.emplace_back(row, j);
    ++row;
  }

  // Hessian structure: the diagonal plus every pair within a chain (lower triangle)
  std::set<std::pair<int, int>> hs;
  for (int i = 0; i < n_; ++i) hs.emplace(i, i);
  auto add_chain = [&](const std::vector<int>& c) {
    for (int a : c)
      for (int b : c)
        if (a >= b) hs.emplace(a, b);
  };
  for (const auto& c : chain_) add_chain(c);
  for (const auto& c : sensor_chain_) add_chain(c);
  hess_.assign(hs.begin(), hs.end());
  sensor_eval_.resize(sensors_.size());
}

void FingerPostureNlp::bounds(Eigen::Ref<Eigen::VectorXd> x_l, Eigen::Ref<Eigen::VectorXd> x_u,
                              Eigen::Ref<Eigen::VectorXd> g_l, Eigen::Ref<Eigen::VectorXd> g_u) const {
  x_l = lower_;
  x_u = upper_;
  for (int r = 0; r < row_sensors_; ++r) g_l[r] = g_u[r] = 0.0;  // targets and coupling: equal
  for (int r = row_sensors_; r < m_; ++r) {
    g_l[r] = options_.clearance;
    g_u[r] = kNlpInfinity;
  }
}

Eigen::VectorXd FingerPostureNlp::start() const {
  Eigen::VectorXd x(n_);
  int off = 0;
  for (const PostureHand& h : hands_) {
    const int k = h.model->num_joints();
    x.segment(off, k) = h.q_start.size() ? h.q_start : h.model->neutral();
    off += k;
  }
  return x;
}

double FingerPostureNlp::displacement(const Eigen::VectorXd& x) const {
  return (w_.array() * (x - qN_).array().square()).sum();
}

void FingerPostureNlp::set_point(const Eigen::Ref<const Eigen::VectorXd>& x) {
  forward_kinematics(tree_, x, &state_);
  if (options_.obstacle == nullptr) return;
  for (size_t s = 0; s < sensors_.size(); ++s) {
    const Sensor& sn = sensors_[s];
    const Eigen::Vector3d p_W = sn.link < 0 ? sn.p_L : Eigen::Vector3d(state_.X_BL[sn.link] * sn.p_L);
    const MeshDistanceResult r = options_.obstacle->query(X_OW_ * p_W);
    SensorEval& e = sensor_eval_[s];
    e.sd = r.signed_distance;
    Eigen::Vector3d g_O = r.normal;
    if (r.distance > 1e-12) g_O = (X_OW_ * p_W - r.closest) / r.distance * (r.inside ? -1.0 : 1.0);
    e.grad_W = options_.X_WO.linear() * g_O;
  }
}

Eigen::Vector3d FingerPostureNlp::tip_W(int k) const {
  return point_position(state_, tip_link_[k], tip_p_L_[k]);
}

std::vector<double> FingerPostureNlp::sensor_clearances() const {
  std::vector<double> out;
  for (size_t s = 0; s < sensors_.size(); ++s) out.push_back(sensor_eval_[s].sd - sensors_[s].radius);
  return out;
}

double FingerPostureNlp::objective() {
  const double f = displacement(state_.q);
  if (phase_ == 1) return f;
  double v = 0.0;
  for (size_t k = 0; k < targets_.size(); ++k) v += (tip_W(static_cast<int>(k)) - targets_[k].p_W).squaredNorm();
  return kViolationScale * v + kRegularisation * f;
}

void FingerPostureNlp::objective_gradient(Eigen::Ref<Eigen::VectorXd> grad) {
  const Eigen::VectorXd gf = 2.0 * (w_.array() * (state_.q - qN_).array()).matrix();
  if (phase_ == 1) {
    grad = gf;
    return;
  }
  grad = kRegularisation * gf;
  for (size_t k = 0; k < targets_.size(); ++k) {
    const Eigen::Vector3d r = tip_W(static_cast<int>(k)) - targets_[k].p_W;
    const Eigen::Vector3d p = tip_W(static_cast<int>(k));
    for (int j : chain_[k]) {
      const Eigen::Vector3d z = state_.X_BJ[j].linear().col(2);
      const Eigen::Vector3d Jj = tree_.joints[j].sign * z.cross(p - state_.X_BJ[j].translation());
      grad[j] += 2.0 * kViolationScale * Jj.dot(r);
    }
  }
}

void FingerPostureNlp::constraints(Eigen::Ref<Eigen::VectorXd> g) {
  if (phase_ == 1)
    for (size_t k = 0; k < targets_.size(); ++k)
      g.segment<3>(row_targets_ + 3 * static_cast<int>(k)) = tip_W(static_cast<int>(k)) - targets_[k].p_W;
  for (size_t i = 0; i < coupling_.size(); ++i)
    g[row_coupling_ + static_cast<int>(i)] =
        state_.q[coupling_[i].second] - options_.coupling_ratio * state_.q[coupling_[i].first];
  int row = row_sensors_;
  for (size_t s = 0; s < sensors_.size(); ++s) {
    if (sensors_[s].link < 0) continue;
    g[row++] = sensor_eval_[s].sd - sensors_[s].radius;
  }
}

void FingerPostureNlp::jacobian_values(Eigen::Ref<Eigen::VectorXd> values) {
  Eigen::Index v = 0;
  auto column = [&](int j, const Eigen::Vector3d& p) -> Eigen::Vector3d {
    const Eigen::Vector3d z = state_.X_BJ[j].linear().col(2);
    return tree_.joints[j].sign * z.cross(p - state_.X_BJ[j].translation());
  };
  if (phase_ == 1)
    for (size_t k = 0; k < targets_.size(); ++k) {
      const Eigen::Vector3d p = tip_W(static_cast<int>(k));
      std::vector<Eigen::Vector3d> cols;
      for (int j : chain_[k]) cols.push_back(column(j, p));
      for (int c = 0; c < 3; ++c)
        for (const Eigen::Vector3d& col : cols) values[v++] = col[c];
    }
  for (size_t i = 0; i < coupling_.size(); ++i) {
    values[v++] = -options_.coupling_ratio;
    values[v++] = 1.0;
  }
  for (size_t s = 0; s < sensors_.size(); ++s) {
    if (sensors_[s].link < 0) continue;
    const Eigen::Vector3d p = state_.X_BL[sensors_[s].link] * sensors_[s].p_L;
    for (int j : sensor_chain_[s]) values[v++] = sensor_eval_[s].grad_W.dot(column(j, p));
  }
  GS_CHECK(v == values.size());
}

void FingerPostureNlp::hessian_values(double sigma, const Eigen::Ref<const Eigen::VectorXd>& lambda,
                                      Eigen::Ref<Eigen::VectorXd> values) {
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n_, n_);
  // objective
  const double fs = phase_ == 1 ? 1.0 : kRegularisation;
  H.diagonal() += sigma * fs * 2.0 * w_;
  if (phase_ == 2) {
    // K sum |r|^2: 2K (J^T J + sum_c r_c d2p_c)
    for (size_t k = 0; k < targets_.size(); ++k) {
      const int link = tip_link_[k];
      const Eigen::Vector3d r = tip_W(static_cast<int>(k)) - targets_[k].p_W;
      const Eigen::Matrix3Xd J = point_jacobian(tree_, state_, link, tip_p_L_[k]);
      for (int a : chain_[k])
        for (int b : chain_[k]) H(a, b) += sigma * 2.0 * kViolationScale * J.col(a).dot(J.col(b));
      add_point_hessian(tree_, state_, link, tip_p_L_[k], sigma * 2.0 * kViolationScale * r, &H);
    }
  } else {
    for (size_t k = 0; k < targets_.size(); ++k)
      add_point_hessian(tree_, state_, tip_link_[k], tip_p_L_[k],
                        lambda.segment<3>(row_targets_ + 3 * static_cast<int>(k)), &H);
  }
  // coupling rows are linear. sensor rows: lambda grad_sd . d2p (exact where the closest point
  // lies inside a face, where sd is linear in p; the curvature of sd at edges and vertices is
  // left out)
  int row = row_sensors_;
  for (size_t s = 0; s < sensors_.size(); ++s) {
    if (sensors_[s].link < 0) continue;
    add_point_hessian(tree_, state_, sensors_[s].link, sensors_[s].p_L,
                      lambda[row] * sensor_eval_[s].grad_W, &H);
    ++row;
  }
  for (size_t k = 0; k < hess_.size(); ++k)
    values[static_cast<Eigen::Index>(k)] = H(hess_[k].first, hess_[k].second);
}

// ---------------------------------------------------------------------------------------------
// the driver

const char* finger_posture_status_name(FingerPostureStatus s) {
  switch (s) {
    case FingerPostureStatus::kSolved: return "solved";
    case FingerPostureStatus::kInfeasible: return "infeasible";
    case FingerPostureStatus::kOutsideWorkspace: return "outside_workspace";
    case FingerPostureStatus::kSolverFailed: return "solver_failed";
  }
  return "solver_failed";
}

namespace {


void validate(const std::vector<PostureHand>& hands, const std::vector<FingertipTarget>& targets,
              const FingerPostureOptions& o) {
  if (hands.empty()) throw InputError("finger posture: no hands given");
  if (hands.size() > 2) throw InputError("finger posture: " + std::to_string(hands.size()) + " hands given, at most 2");
  for (size_t h = 0; h < hands.size(); ++h) {
    const PostureHand& ph = hands[h];
    const std::string where = "finger posture: hand " + std::to_string(h + 1);
    if (ph.model == nullptr) throw InputError(where + ": no model");
    const int n = ph.model->num_joints();
    if (!ph.X_WH.matrix().allFinite()) throw InputError(where + ": pose is not finite");
    if (ph.q_start.size() != 0) {
      if (ph.q_start.size() != n)
        throw InputError(where + ": start posture has " + std::to_string(ph.q_start.size()) +
                         " angles, expected " + std::to_string(n));
      if (!ph.q_start.allFinite()) throw InputError(where + ": start posture is not finite");
      if (int bad = ph.model->first_limit_violation(ph.q_start, 1e-9); bad >= 0) {
        std::ostringstream os;
        os << where << ": start angle " << ph.model->tree.joints[bad].name << " = "
           << ph.q_start[bad] / kDeg << " deg is outside its limits";
        throw InputError(os.str());
      }
    }
    if (ph.weights.size() != 0) {
      if (ph.weights.size() != n)
        throw InputError(where + ": " + std::to_string(ph.weights.size()) + " weights, expected " +
                         std::to_string(n));
      for (int i = 0; i < n; ++i)
        if (!(ph.weights[i] > 0) || !std::isfinite(ph.weights[i]))
          throw InputError(where + ": weight " + std::to_string(i + 1) + " = " +
                           format_number(ph.weights[i]) + " is not positive");
    }
  }
  std::set<std::pair<int, int>> seen;
  for (size_t k = 0; k < targets.size(); ++k) {
    const FingertipTarget& t = targets[k];
    const std::string where = "finger posture: target " + std::to_string(k + 1);
    if (t.hand < 0 || t.hand >= static_cast<int>(hands.size()))
      throw InputError(where + ": hand index " + std::to_string(t.hand) + " is out of range");
    const int f = static_cast<int>(t.finger);
    if (f < 0 || f >= kNumFingers) throw InputError(where + ": bad finger " + std::to_string(f));
    if (!t.p_W.allFinite()) throw InputError(where + ": point is not finite");
    if (!seen.emplace(t.hand, f).second)
      throw InputError(where + ": second target for the " + finger_name(t.finger) + " fingertip of hand " +
                       std::to_string(t.hand + 1));
  }
  if (!(o.tolerance > 0) || !std::isfinite(o.tolerance))
    throw InputError("finger posture: tolerance " + format_number(o.tolerance) + " m is not positive");
  if (!(o.coupling_ratio >= 0 && o.coupling_ratio <= 1.5))
    throw InputError("finger posture: coupling ratio " + format_number(o.coupling_ratio) + " is outside 0..1.5");
  if (!(o.clearance >= 0) || !std::isfinite(o.clearance))
    throw InputError("finger posture: clearance " + format_number(o.clearance) + " m is negative");
  if (!(o.tip_sensor_shrink > 0 && o.tip_sensor_shrink <= 1))
    throw InputError("finger posture: tip sensor shrink " + format_number(o.tip_sensor_shrink) +
                     " is outside (0, 1]");
  if (o.max_iterations < 1) throw InputError("finger posture: max_iterations must be >= 1");
  if (!(o.max_seconds > 0)) throw InputError("finger posture: max_seconds must be positive");
}

// fills q per hand, tips, residuals, clearance and coupling error at x
void evaluate(FingerPostureNlp& nlp, const std::vector<PostureHand>& hands,
              const std::vector<FingertipTarget>& targets, const FingerPostureOptions& o,
              const Eigen::VectorXd& x, FingerPostureResult* out) {
  nlp.set_point(x);
  out->q.clear();
  int off = 0;
  for (const PostureHand& h : hands) {
    out->q.push_back(x.segment(off, h.model->num_joints()));
    off += h.model->num_joints();
  }
  out->max_residual = 0.0;
  for (size_t k = 0; k < targets.size(); ++k) {
    FingertipResult& t = out->tips[k];
    t.reached_W = nlp.tip_W(static_cast<int>(k));
    t.residual = (t.reached_W - t.target_W).norm();
    out->max_residual = std::max(out->max_residual, t.residual);
  }
  out->objective = nlp.displacement(x);
  out->min_clearance = std::numeric_limits<double>::infinity();
  if (o.obstacle != nullptr)
    for (double c : nlp.sensor_clearances()) out->min_clearance = std::min(out->min_clearance, c);
  out->max_coupling_error = 0.0;
  if (o.coupling) {
    for (size_t h = 0; h < hands.size(); ++h)
      for (const char* f : {"index", "middle", "ring", "little"}) {
        const Eigen::VectorXd& q = out->q[h];
        const double e = q[hands[h].model->joint_index(std::string(f) + "_dip_flexion")] -
                         o.coupling_ratio * q[hands[h].model->joint_index(std::string(f) + "_pip_flexion")];
        out->max_coupling_error = std::max(out->max_coupling_error, std::abs(e));
      }
  }
}

// the constraints other than the targets hold at the evaluated point
bool side_constraints_hold(const FingerPostureResult& r, const FingerPostureOptions& o) {
  if (o.coupling && r.max_coupling_error > 1e-6) return false;
  // moving sensors: within 10 um of the clearance (palm sensors are fixed and not counted
  // here; they are reported in min_clearance)
  return true;
}

bool moving_sensors_clear(FingerPostureNlp& nlp, const FingerPostureOptions& o) {
  if (o.obstacle == nullptr) return true;
  Eigen::VectorXd g(nlp.num_constraints());
  nlp.constraints(g);
  Eigen::VectorXd gl(nlp.num_constraints()), gu(nlp.num_constraints());
  Eigen::VectorXd xl(nlp.num_variables()), xu(nlp.num_variables());
  nlp.bounds(xl, xu, gl, gu);
  for (int i = 0; i < g.size(); ++i)
    if (gu[i] >= kNlpInfinity && g[i] < gl[i] - 1e-5) return false;
  return true;
}

}  // namespace

FingerPostureResult predict_finger_posture(const std::vector<PostureHand>& hands,
                                           const std::vector<FingertipTarget>& targets,
                                           const FingerPostureOptions& options) {
  validate(hands, targets, options);
  const auto t0 = std::chrono::steady_clock::now();
  FingerPostureResult out;
  out.tips.resize(targets.size());
  for (size_t k = 0; k < targets.size(); ++k) {
    out.tips[k].hand = targets[k].hand;
    out.tips[k].finger = targets[k].finger;
    out.tips[k].target_W = targets[k].p_W;
  }
  auto finish = [&](FingerPostureStatus s) {
    out.status = s;
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return out;
  };

  FingerPostureNlp p1(hands, targets, options, 1);
  const Eigen::VectorXd x_start = p1.start();

  // workspaces (built here when the caller gave none)
  std::vector<std::unique_ptr<FingerWorkspace>> own(hands.size());
  auto workspace = [&](int h) -> const FingerWorkspace& {
    if (hands[h].workspace) return *hands[h].workspace;
    if (!own[h]) own[h] = std::make_unique<FingerWorkspace>(build_finger_workspace(*hands[h].model));
    return *own[h];
  };
  // precise check of target k: true when outside (out.tips updated)
  auto check_precise = [&](size_t k) {
    const FingertipTarget& t = targets[k];
    const Eigen::Vector3d p_H = hands[t.hand].X_WH.inverse() * t.p_W;
    const double d = finger_reach_distance(*hands[t.hand].model, workspace(t.hand), t.finger, p_H);
    out.tips[k].outside_by = d;
    out.tips[k].outside_workspace = d > options.tolerance;
    return out.tips[k].outside_workspace;
  };

  // 1. workspace check before solving: a target further from every sample of its finger than
  // the sampling gap is certainly outside; the precise distance is then computed
  if (options.workspace_check) {
    bool any = false;
    for (size_t k = 0; k < targets.size(); ++k) {
      const FingertipTarget& t = targets[k];
      const FingerReach& fr = workspace(t.hand).fingers[static_cast<int>(t.finger)];
      const Eigen::Vector3d p_H = hands[t.hand].X_WH.inverse() * t.p_W;
      double d2 = std::numeric_limits<double>::infinity();
      for (const Eigen::Vector3d& s : fr.samples_H) d2 = std::min(d2, (s - p_H).squaredNorm());
      if (std::sqrt(d2) > fr.sample_gap && check_precise(k)) any = true;
    }
    if (any) {
      evaluate(p1, hands, targets, options, x_start, &out);
      return finish(FingerPostureStatus::kOutsideWorkspace);
    }
  }

  NlpOptions no;
  no.max_iterations = options.max_iterations;
  no.max_seconds = options.max_seconds;
  no.constraint_tolerance = std::min(1e-7, options.tolerance * 1e-3);
  auto good = [&](FingerPostureNlp& nlp) {
    return out.max_residual <= options.tolerance && side_constraints_hold(out, options) &&
           moving_sensors_clear(nlp, options);
  };

  // 2. phase 1: Eq. 5.1-5.3 from the start posture. first the dense local solver (damped least
  // squares onto the targets, then active-set Newton steps); its result counts only when
  // check_kkt certifies it as a local optimum of the same problem, otherwise Ipopt solves it
  if (options.local_solver) {
    LocalNlpOptions lo;
    lo.kkt.constraint = no.constraint_tolerance;
    const NlpResult rl = solve_nlp_local(p1, x_start, lo);
    out.iterations = rl.iterations;
    if (rl.status == NlpStatus::kSolved) {
      out.phases = 1;
      out.solver_status = rl.status;
      out.local_solver_used = true;
      evaluate(p1, hands, targets, options, rl.x, &out);
      if (good(p1)) return finish(FingerPostureStatus::kSolved);
      out.local_solver_used = false;
    }
  }
  NlpResult r1 = solve_nlp(p1, x_start, no);
  out.phases = 1;
  out.iterations += r1.iterations;
  out.solver_status = r1.status;
  evaluate(p1, hands, targets, options, r1.x, &out);
  if (nlp_status_converged(r1.status) && good(p1)) return finish(FingerPostureStatus::kSolved);

  // 3. phase 2: minimal violation of the targets under the other constraints
  FingerPostureNlp p2(hands, targets, options, 2);
  NlpResult r2 = solve_nlp(p2, x_start, no);
  out.phases = 2;
  out.iterations += r2.iterations;
  out.solver_status = r2.status;
  evaluate(p2, hands, targets, options, r2.x, &out);
  if (good(p2)) {
    // the targets are reachable after all: polish towards Eq. 5.1 from the phase-2 posture
    NlpResult r3 = solve_nlp(p1, r2.x, no);
    out.phases = 3;
    out.iterations += r3.iterations;
    FingerPostureResult keep = out;
    evaluate(p1, hands, targets, options, r3.x, &out);
    if (nlp_status_converged(r3.status) && good(p1)) {
      out.solver_status = r3.status;
      return finish(FingerPostureStatus::kSolved);
    }
    out = keep;
    evaluate(p2, hands, targets, options, r2.x, &out);
    return finish(FingerPostureStatus::kSolved);
  }
  if (!nlp_status_converged(r2.status) && r2.status != NlpStatus::kSearchDirectionTooSmall)
    return finish(FingerPostureStatus::kSolverFailed);

  // 4. not reachable: explain with the workspace check, else report the minimal violation
  if (options.workspace_check) {
    bool any = false;
    for (size_t k = 0; k < targets.size(); ++k)
      if (out.tips[k].residual > options.tolerance && check_precise(k)) any = true;
    if (any) {
      std::vector<FingertipResult> tips = out.tips;
      evaluate(p1, hands, targets, options, x_start, &out);
      for (size_t k = 0; k < tips.size(); ++k) {
        out.tips[k].outside_workspace = tips[k].outside_workspace;
        out.tips[k].outside_by = tips[k].outside_by;
      }
      return finish(FingerPostureStatus::kOutsideWorkspace);
    }
  }
  return finish(FingerPostureStatus::kInfeasible);
}

}  // namespace gs
