// The flexion chains of the fingers (finger_chains.h).
#include <graspsim/planner/finger_chains.h>

#include <algorithm>
#include <string>

namespace gs {

std::array<FingerChain, kNumFingers> finger_flexion_chains(const HandModel& m, const ClosingCoupling& c) {
  std::array<FingerChain, kNumFingers> chains;
  for (int j = 0; j < m.num_joints(); ++j) {
    const std::string& l = m.labels[static_cast<size_t>(j)];
    const bool thumb = m.joint_finger[static_cast<size_t>(j)] == Finger::kThumb;
    double r = 0.0;
    if (l.find("cmc_flexion") != std::string::npos) r = thumb ? c.thumb_cmc : 0.0;
    else if (l.find("mcp_flexion") != std::string::npos) r = thumb ? c.thumb_mcp : c.finger_mcp;
    else if (l.find("pip_flexion") != std::string::npos) r = c.finger_pip;
    else if (l.find("dip_flexion") != std::string::npos) r = c.finger_dip;
    else if (l.find("ip_flexion") != std::string::npos) r = c.thumb_ip;
    if (r > 0.0) {
      FingerChain& ch = chains[static_cast<size_t>(m.joint_finger[static_cast<size_t>(j)])];
      ch.joints.push_back(j);
      ch.ratio.push_back(r);
    }
  }
  return chains;
}

bool flex_finger(const HandModel& m, const FingerChain& chain, double delta, Eigen::VectorXd* q) {
  bool moved = false;
  for (size_t k = 0; k < chain.joints.size(); ++k) {
    const int j = chain.joints[k];
    const KinematicJoint& kj = m.tree.joints[static_cast<size_t>(j)];
    const double v = std::clamp((*q)[j] + chain.ratio[k] * delta, kj.lower, kj.upper);
    moved = moved || v != (*q)[j];
    (*q)[j] = v;
  }
  return moved;
}

}  // namespace gs
