// kinematics.h: Denavit-Hartenberg forward kinematics on a tree and analytic point Jacobians
#include <graspsim/planner/error.h>
#include <graspsim/planner/kinematics.h>
#include <graspsim/planner/format.h>

#include <cmath>
#include <sstream>

namespace gs {

Eigen::Isometry3d dh_transform(const DhParams& dh, double theta) {
  // eq. 2.1 written out
  const double t = dh.theta0 + theta;
  const double ct = std::cos(t), st = std::sin(t);
  const double ca = std::cos(dh.alpha), sa = std::sin(dh.alpha);
  Eigen::Matrix4d m;
  m << ct, -ca * st, sa * st, dh.a * ct,
       st, ca * ct, -sa * ct, dh.a * st,
       0.0, sa, ca, dh.d,
       0.0, 0.0, 0.0, 1.0;
  Eigen::Isometry3d X;
  X.matrix() = m;
  return X;
}

int KinematicTree::find(const std::string& name) const {
  for (int i = 0; i < num_joints(); ++i)
    if (joints[i].name == name) return i;
  return -1;
}

void KinematicTree::validate() const {
  for (int i = 0; i < num_joints(); ++i) {
    const KinematicJoint& j = joints[i];
    std::ostringstream where;
    where << "kinematic joint " << i << " '" << j.name << "'";
    if (j.parent < -1 || j.parent >= i)
      throw InputError(where.str() + ": parent index " + std::to_string(j.parent) +
                       " is not an earlier joint");
    if (j.sign != 1.0 && j.sign != -1.0)
      throw InputError(where.str() + ": sign " + std::to_string(j.sign) + " is not +1 or -1");
    if (!std::isfinite(j.lower) || !std::isfinite(j.upper) || j.lower > j.upper)
      throw InputError(where.str() + ": limits [" + format_number(j.lower) + ", " +
                       format_number(j.upper) + "] are not an interval");
    if (!j.X_PJ.matrix().allFinite() || !std::isfinite(j.dh.a) || !std::isfinite(j.dh.alpha) ||
        !std::isfinite(j.dh.d) || !std::isfinite(j.dh.theta0))
      throw InputError(where.str() + ": non-finite geometry");
  }
}

void forward_kinematics(const KinematicTree& tree, const Eigen::VectorXd& q,
                        KinematicState* state) {
  const int n = tree.num_joints();
  GS_CHECK(q.size() == n);
  state->q = q;
  state->X_BJ.resize(n);
  state->X_BL.resize(n);
  // parents come first, so one pass suffices
  for (int i = 0; i < n; ++i) {
    const KinematicJoint& j = tree.joints[i];
    const Eigen::Isometry3d X_BP =
        j.parent < 0 ? Eigen::Isometry3d::Identity() : state->X_BL[j.parent];
    state->X_BJ[i] = X_BP * j.X_PJ;
    state->X_BL[i] = state->X_BJ[i] * dh_transform(j.dh, j.sign * q[i]);
  }
}

Eigen::Vector3d point_position(const KinematicState& state, int link,
                               const Eigen::Vector3d& p_L) {
  if (link < 0) return p_L;
  return state.X_BL[link] * p_L;
}

bool joint_moves_link(const KinematicTree& tree, int joint, int link) {
  for (int k = link; k >= 0; k = tree.joints[k].parent)
    if (k == joint) return true;
  return false;
}

Eigen::Matrix3Xd point_jacobian(const KinematicTree& tree, const KinematicState& state,
                                int link, const Eigen::Vector3d& p_L) {
  if (link < 0) return Eigen::Matrix3Xd::Zero(3, tree.num_joints());
  return point_jacobian_B(tree, state, link, state.X_BL[link] * p_L);
}

Eigen::Matrix3Xd point_jacobian_B(const KinematicTree& tree, const KinematicState& state, int link,
                                  const Eigen::Vector3d& p_B) {
  const int n = tree.num_joints();
  Eigen::Matrix3Xd J = Eigen::Matrix3Xd::Zero(3, n);
  if (link < 0) return J;
  // walk from the link up to the base through its ancestors
  for (int k = link; k >= 0; k = tree.joints[k].parent) {
    const Eigen::Vector3d z = state.X_BJ[k].linear().col(2);
    const Eigen::Vector3d o = state.X_BJ[k].translation();
    J.col(k) = tree.joints[k].sign * z.cross(p_B - o);
  }
  return J;
}

}  // namespace gs
