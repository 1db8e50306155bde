// Shared fixtures of the planner tests: the default right hand and the default grasp database,
// each loaded once per test program.
#pragma once

#include <graspsim/planner/grasp_database.h>
#include <graspsim/planner/hand_model.h>

namespace gs::test {

inline const HandModel& hand() {
  static const HandModel h = load_hand_model(HandSide::kRight, HandSize{});
  return h;
}

inline const GraspDatabase& db() {
  static const GraspDatabase d = load_grasp_database(default_grasp_database_path(), hand());
  return d;
}

}  // namespace gs::test
