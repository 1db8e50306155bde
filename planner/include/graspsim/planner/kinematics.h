// Denavit-Hartenberg kinematics (thesis Eq. 2.1-2.2) on a kinematic tree:
// forward kinematics of every link frame and analytic Jacobians of points on links.
//
// Model/state split: a KinematicTree is constant; forward_kinematics() fills a
// KinematicState for one joint vector q, and the Jacobians read that state.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <string>
#include <vector>

namespace gs {

// the four DH parameters of Eq. 2.1 (lengths in m, angles in rad). the joint angle q
// enters as theta_i = theta0 + q.
struct DhParams {
  double a = 0.0;       // distance between z_{i-1} and z_i along x_i
  double alpha = 0.0;   // angle from z_{i-1} to z_i about x_i
  double d = 0.0;       // distance between x_{i-1} and x_i along z_{i-1}
  double theta0 = 0.0;  // angle from x_{i-1} to x_i about z_{i-1} at q = 0
};

// Eq. 2.1: the transform from frame i-1 to frame i for joint angle theta (rad), i.e.
// Rz(theta) Tz(d) Tx(a) Rx(alpha) with theta = dh.theta0 + theta.
Eigen::Isometry3d dh_transform(const DhParams& dh, double theta);

// one revolute joint of the tree. the joint rotates about the z axis of its joint frame J,
// which sits at X_PJ in the parent link's frame P (the tree base frame B for parent -1).
// the child link frame is L = J * dh_transform(dh, sign * q).
struct KinematicJoint {
  std::string name;
  int parent = -1;  // index of the parent joint/link; -1 = the base frame; must be < own index
  Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();
  DhParams dh;
  double sign = 1.0;  // +1 or -1: q multiplier (mirrored chains keep the meaning of q)
  double lower = 0.0, upper = 0.0;  // joint limits on q, rad
};

// a tree of revolute joints in topological order (parents before children). link i is the
// body moved by joint i.
struct KinematicTree {
  std::vector<KinematicJoint> joints;
  int num_joints() const { return static_cast<int>(joints.size()); }
  // index of the joint named name, or -1
  int find(const std::string& name) const;
  // throws InputError if a parent index is out of order, a sign is not +-1, a limit pair is
  // inverted or a value is not finite
  void validate() const;
};

// link and joint frames in the base frame B for one q.
struct KinematicState {
  Eigen::VectorXd q;
  std::vector<Eigen::Isometry3d> X_BJ;  // joint frames (axis = z, before the rotation)
  std::vector<Eigen::Isometry3d> X_BL;  // link frames (Eq. 2.2 products)
};

// Eq. 2.2 over the tree. q has tree.num_joints() entries (rad); X_B0 is not applied: frames
// are in the tree's base frame B. precondition: q.size() == num_joints (aborts otherwise).
void forward_kinematics(const KinematicTree& tree, const Eigen::VectorXd& q,
                        KinematicState* state);

// the point p_L fixed on link `link` (-1 = base) in frame B, for a state.
Eigen::Vector3d point_position(const KinematicState& state, int link,
                               const Eigen::Vector3d& p_L);

// analytic 3 x n Jacobian d p_B / d q of the point p_L fixed on link `link`, in frame B:
// column j is sign_j * z_j x (p - o_j) for every ancestor joint j of the link, 0 otherwise.
Eigen::Matrix3Xd point_jacobian(const KinematicTree& tree, const KinematicState& state,
                                int link, const Eigen::Vector3d& p_L);
// the same Jacobian for the point p_B given in frame B (moving with link `link`)
Eigen::Matrix3Xd point_jacobian_B(const KinematicTree& tree, const KinematicState& state, int link,
                                  const Eigen::Vector3d& p_B);

// true when joint j is link or an ancestor of link (a joint that moves it)
bool joint_moves_link(const KinematicTree& tree, int joint, int link);

}  // namespace gs
