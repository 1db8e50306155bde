// The flexion chains of the fingers and their closing coupling: how the joints of a finger
// move together when it closes (or opens) by one parameter. Used by the physics closing
// (engine/grasp_physics.h) and by the alignment, which opens fingers that press into the
// object (alignment.h).
#pragma once

#include <graspsim/planner/hand_model.h>

#include <array>
#include <vector>

namespace gs {

// the coupling inside a finger: while a finger closes, its flexion joints advance together in
// these ratios (per unit of the finger's closing parameter). from the joint ranges and the
// measured DIP ~ 2/3 PIP coupling (REFERENCE.md s2): MCP 1, PIP 1.25 (100/80 deg ranges),
// DIP 0.83 (2/3 of PIP); thumb CMC flexion 0.5, MCP 1, IP 1.2 (80/55 deg ranges, slowed).
// A finger's DIP stops once it is max_dip_over_pip times its PIP flexion: a person's DIP follows
// the PIP (the deep flexor crosses both; DIP/PIP 0.3-1.1 in flexed fingers, REFERENCE.md s8),
// so a finger whose middle phalanx touches first does not go on curling only its tip (1.0: inside
// the validity check's 1.1 with room for a start posture's own ratio).
struct ClosingCoupling {
  double finger_mcp = 1.0, finger_pip = 1.25, finger_dip = 0.83;
  double thumb_cmc = 0.5, thumb_mcp = 1.0, thumb_ip = 1.2;
  double max_dip_over_pip = 1.0;
};

// a finger's flexion joints (model joint indices, in chain order) with their ratios
struct FingerChain {
  std::vector<int> joints;
  std::vector<double> ratio;
};

// the chains of the five fingers (Finger order), found by the joints' anatomical labels
// (*_mcp_flexion, *_pip_flexion, *_dip_flexion, thumb cmc/mcp/ip flexion); the palm-arch and
// abduction joints are in no chain
std::array<FingerChain, kNumFingers> finger_flexion_chains(const HandModel& model,
                                                           const ClosingCoupling& coupling = {});

// moves the chain's joints in q by delta (rad of the closing parameter; > 0 closes, < 0 opens)
// times their ratios, each clamped to its joint limits. -> whether any joint moved
bool flex_finger(const HandModel& model, const FingerChain& chain, double delta, Eigen::VectorXd* q);

}  // namespace gs
