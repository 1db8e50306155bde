// Putting the palm on the surface without overlap: the wrist pose of an aligned grasp moved
// along the hand's z axis (the palm normal, H frame: the palm faces -z) so that the palm prisms
// end just outside the object, touching it when the grasp shape needs the palm. The fingers are
// left to the closing, which opens a finger that overlaps and flexes every finger until it
// touches (engine/grasp_physics.h). The alignment accepts presses of up to 6 mm of soft tissue
// (alignment.h); this stage removes them before any contact is measured or simulated.
//
// The palm's smallest gap g(s) at offset s along z_H is 1-Lipschitz in s (a translation by ds
// moves every point by |ds|), so a bracket and bisection to `resolution` put it within
// resolution of the target gap (touch_tolerance / 2).
#pragma once

#include <graspsim/planner/hand_model.h>
#include <graspsim/planner/kinematics.h>
#include <graspsim/planner/mesh_distance.h>

#include <Eigen/Geometry>

#include <string>

namespace gs {

struct PalmSeatOptions {
  double touch_tolerance = 0.0005;  // m: the palm touches when its gap is at most this (> 0)
  double max_backoff = 0.03;        // m: the wrist moves back at most this far (>= 0)
  double max_approach = 0.015;      // m: and towards the object at most this far (>= 0)
  double resolution = 5e-5;         // m, of the bisection (> 0)
};

enum class PalmSeatStatus {
  kUnchanged,     // nothing to do: the palm is clear (and touches, when needed)
  kBackedOff,     // the palm overlapped: the wrist moved back until it just clears
  kApproached,    // the needed palm did not touch: the wrist moved in until it touches
  kCannotClear,   // the palm still overlaps after max_backoff: X_OH unchanged
  kCannotReach,   // the needed palm does not reach the object within max_approach: X_OH unchanged
};
const char* palm_seat_status_name(PalmSeatStatus s);

struct PalmSeatResult {
  PalmSeatStatus status = PalmSeatStatus::kUnchanged;
  Eigen::Isometry3d X_OH = Eigen::Isometry3d::Identity();  // the seated wrist pose
  double offset = 0.0;      // m along z_H (> 0: away from the palm side)
  double gap_before = 0.0;  // m, the palm's smallest gap at the given pose (inf: beyond 10 mm)
  double gap = 0.0;         // m, at the seated pose
  int evaluations = 0;      // palm clearance evaluations
};

// seats the palm of `hand` in posture state (forward_kinematics of q) at X_OH on the object.
// palm_needed: the shape's palm must touch. Throws InputError for bad options.
PalmSeatResult seat_palm(const HandModel& hand, const KinematicState& state, const MeshDistance& object,
                         const Eigen::Isometry3d& X_OH, bool palm_needed, const PalmSeatOptions& options = {});

}  // namespace gs
