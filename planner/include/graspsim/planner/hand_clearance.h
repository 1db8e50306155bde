// The clearance of every collider of the hand (the phalanx and thumb-metacarpal capsules and the
// palm prisms of models/hand.json, the shapes the physics collides) to an object mesh: the
// signed gap per collider, > 0 apart, < 0 overlapping by that depth. This is the measure behind
// a grasp's validity ("no collider deeper than 1 mm", "the fingers the shape needs touch").
//
// Capsules: gap = min over the axis of the signed distance to the mesh, minus the radius. The
// axis is sampled every `capsule_step` and the smallest sample refined by a golden-section
// search on its two neighbouring intervals; the signed distance is 1-Lipschitz, so the
// sampled minimum is within capsule_step / 2 of the true one and the refinement usually closes
// that gap. Prisms (convex): the smaller of the signed distances of points on the prism's
// surface (a grid of spacing convex_step on the palmar face and the sides, plus the corners:
// an object reaches the dorsal face only through those) and minus the depth
// of the mesh inside the prism: every mesh triangle is clipped to the prism and the clipped
// polygon probed (its corners, centroid and the points halfway to them; the depth, the distance
// to the prism's nearest face, is concave over it), so an object edge poking into the palm
// between surface points is seen too (a lower bound of the depth, exact when the deepest point
// is a probe, as for an edge or a face that comes in through the palm's face).
// Signs: closed meshes use the winding-number inside test (MeshDistance::inside), open meshes
// the side of the closest feature. Frames: H hand, O object mesh, X_OH the hand in the object.
#pragma once

#include <graspsim/planner/hand_model.h>
#include <graspsim/planner/kinematics.h>
#include <graspsim/planner/mesh_distance.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <limits>
#include <string>
#include <vector>

namespace gs {

struct HandClearanceOptions {
  // gaps larger than this are not resolved: they are reported as +infinity (m, > 0)
  double max_gap = 0.01;
  double capsule_step = 0.0005;  // m, axis sampling of the capsules (> 0)
  double convex_step = 0.0015;   // m, surface grid of the prisms (> 0)
  bool capsules = true;          // measure the capsules
  bool convexes = true;          // measure the palm prisms
  int finger = -2;               // only the capsules of this finger (Finger as int); -2: all
};

struct ColliderClearance {
  std::string name;    // the collider's name in models/hand.json, e.g. "index_distal", "palm_radial"
  bool capsule = true;  // a capsule (else a convex prism)
  int link = -1;       // model joint index of its link, -1 = the palm frame
  // the finger the collider belongs to (Finger as int), -1 for the palm: the palm prisms
  // on the ring and little carpometacarpal links count as palm
  int finger = -1;
  double gap = std::numeric_limits<double>::infinity();  // m, < 0: overlap depth
  Eigen::Vector3d p_O = Eigen::Vector3d::Zero();  // the collider point of the smallest gap
};

// one entry per collider measured (options.capsules, options.convexes), capsules first, in model order. state = forward_kinematics(hand.tree,
// q). Throws InputError for bad options.
std::vector<ColliderClearance> hand_clearances(const HandModel& hand, const KinematicState& state,
                                               const MeshDistance& object, const Eigen::Isometry3d& X_OH,
                                               const HandClearanceOptions& options = {});

// the deepest overlap over the colliders (m, >= 0; 0 when none overlaps) and its index (-1 when none)
double deepest_overlap(const std::vector<ColliderClearance>& clearances, int* index = nullptr);

// the clearance of every collider above a plane (a support's top: the points p with n . p = d,
// n a unit normal pointing up, frame W): the smallest n . p - d over the collider's surface
// (a capsule: its lower end minus its radius; a prism: its lowest corner), > 0 above the
// plane, < 0 below it by that depth; p_O holds that lowest point (frame W). One entry per
// collider, capsules first, in model order. Throws InputError for a normal that is not unit.
std::vector<ColliderClearance> hand_plane_clearances(const HandModel& hand, const KinematicState& state,
                                                     const Eigen::Isometry3d& X_WH, const Eigen::Vector3d& n_W,
                                                     double d);

}  // namespace gs
