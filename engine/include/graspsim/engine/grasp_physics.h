// The physics check of a grasp (issue 6): close the hand on the object kinematically, then
// hold the closed posture with torque-limited position motors in Bullet and measure how much
// disturbance the grasp holds: gravity along the six axis directions, forces and torques
// ramped along +-x, +-y, +-z, and a wrench ramped along the quality's weakest direction.
// See docs/physics.md for the settings (and the REFERENCE.md s6 findings behind them), the
// closing coupling and the hold protocol. Frames: W world, H hand, O object mesh.
#pragma once

#include <graspsim/engine/contacts.h>
#include <graspsim/engine/world.h>
#include <graspsim/planner/finger_chains.h>
#include <graspsim/planner/hand_model.h>
#include <graspsim/planner/mass_properties.h>
#include <graspsim/planner/mesh.h>
#include <graspsim/planner/quality.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace gs {

// ---------------------------------------------------------------------------------------------
// the object as a dynamic body

struct ConvexPiecesOptions {
  // grid cells per largest extent: the surface is cut into cells of side extent / cells and
  // every cell's patch is thickened inward into one convex piece (> 1, <= 64)
  int cells = 8;
  // inward thickness of a piece as a fraction of the cell side, capped at max_thickness (m);
  // halved (up to 3 times) where the inset point would leave a closed solid (thin walls)
  double thickness_fraction = 0.5;
  double max_thickness = 0.01;
  // a mesh whose volume is at least this fraction of its convex hull's is one convex piece
  double convex_ratio = 0.92;
};

// convex pieces (points in the mesh frame O) whose union approximates the solid for contact:
// the convex hull when the mesh is nearly convex, else thickened surface patches (an
// approximate convex decomposition, docs/physics.md). Every piece has >= 4 points. Open
// meshes are cut the same way (no inside checks). Throws InputError for an empty mesh or bad
// options. With the default options the pieces come from a process-wide cache of the last 4
// meshes asked for, by content (mesh_cache.h; ~60 ms for a 16k-triangle scan): repeated hold
// tests of one object, and a prefetch (graspsim.physics.prepare), share one decomposition.
std::vector<std::vector<Eigen::Vector3d>> object_convex_pieces(const TriangleMesh& mesh,
                                                               const ConvexPiecesOptions& options = {});

// ---------------------------------------------------------------------------------------------
// closing the hand (item 2)

struct CloseOptions {
  // which fingers close; every finger, closing or not, is first opened out of an overlap
  std::array<bool, kNumFingers> fingers{true, true, true, true, true};
  ClosingCoupling coupling;
  double max_step_deg = 4.0;       // largest step of the closing parameter, deg (> 0)
  double touch_tolerance = 0.0008;  // m: a link touches when its gap is below this (> 0)
  int max_iterations = 400;        // per finger (>= 1)
};

struct ClosedGrasp {
  Eigen::VectorXd q_start, q;  // rad: the start and the closed posture
  // per link (model joint order): touches the object at the end; gap (m, < 0 penetrating)
  std::vector<bool> link_touches;
  std::vector<double> link_gap;
  std::array<bool, kNumFingers> finger_touches{};
  int touching_links = 0;
  bool palm_touches = false;  // the palm (not moved while closing) touches the object
  int iterations = 0;         // closing steps over all fingers
  std::vector<WorldContact> contacts;  // at the closed posture (normal forces 0: no step)
  // deepest overlap of a phalanx capsule with the exact mesh (m, 0 when none): the closing's
  // own exact measure
  double max_penetration = 0.0;
  // world_penetration at the closed posture (manifolds and sensor spheres; the sensors are
  // larger than the phalanges by design, so touching links show ~1-3 mm here)
  PenetrationReport penetration;
  std::vector<std::string> warnings;   // e.g. a link that already penetrated at the start
};

// flexes the chosen fingers of `hand` from q_start (rad, within limits) until each link
// touches `object` in the world's current poses: each flexion joint advances (in the coupling
// ratios) until its own link or a link beyond it in the finger touches, or its limit.
// Kinematic and exact: gaps are distances from points along each phalanx capsule to the
// object's mesh (MeshDistance), steps are conservative (no point can move farther than the
// gap), so the hand never passes through the object and the object is never pushed.
// Leaves the world's hand in the closed posture. Throws InputError for bad ids, q_start or
// options.
ClosedGrasp close_hand(World& world, int hand, int object, const Eigen::VectorXd& q_start,
                       const CloseOptions& options = {});

// an open posture for power grasps: fingers extended (MCP 5 deg), thumb abducted 50 deg and
// rotated 45 deg into opposition (rad, within the limits of the model)
Eigen::VectorXd open_hand_posture(const HandModel& model);

// places the hand for a power grasp: palm facing along approach_W (the palm normal -z_H
// points along it, the middle finger axis x_H is approach_W x up rotated by roll), moved
// back along -approach_W from the object's centre of mass until every collider of the hand in
// posture q clears the object by `clearance`, shifted by offset_W. Returns X_WH. Throws
// InputError for a zero approach or a posture of the wrong size.
Eigen::Isometry3d place_hand(const HandModel& model, const Eigen::VectorXd& q, const TriangleMesh& object,
                             const Eigen::Isometry3d& X_WO, const Eigen::Vector3d& approach_W,
                             double roll_rad = 0.0, const Eigen::Vector3d& offset_W = Eigen::Vector3d::Zero(),
                             double clearance = 0.002);

// ---------------------------------------------------------------------------------------------
// the hold test (item 3)

struct HoldOptions {
  // dt 1/240 s (REFERENCE.md s6) and 100 solver iterations: with 50 the soft-skin pinch of
  // the 13 g box crept ~1 mm per 0.1 s (solver residual), 100+ held it (docs/physics.md);
  // gravity ignored
  WorldOptions world = [] {
    WorldOptions w;
    w.solver_iterations = 100;
    return w;
  }();
  // kg/m^3 of the hand's colliders in the hold test (soft tissue). docs/physics.md "Speed":
  // 11000 (10x) lets dt 1/120 hold the power wraps at half the cost, but the 13 g pinch then
  // drops in 3-4 of 6 gravity directions, so the default stays
  double hand_density = 1100.0;
  // object body: mass 0 = density x volume (closed mesh needed); friction per object
  double density = 1000.0;  // kg/m^3 (water)
  double mass = 0.0;        // kg (> 0 overrides the density; required for open meshes)
  double object_friction = 0.8;
  double hand_friction = 0.8;  // bullet multiplies the two: mu = 0.64 by default
  bool decompose = true;       // convex pieces for non-convex objects (else one hull)
  ConvexPiecesOptions pieces;
  // the hold (docs/physics.md "The grip"): every joint has a position motor whose torque limit
  // is hold_force x (distance from the joint to its fingertip), at least min_joint_torque. the
  // skin is compliant (bullet contact stiffness and damping on the hand colliders) and has
  // torsional and rolling friction (soft-finger contacts). the default squeeze is a position
  // preload against the skin: stiff motors, each touching finger flexes (closing coupling
  // ratios) until its deepest contact would sit squeeze_force / contact_stiffness deeper, so it
  // pushes with ~squeeze_force; no joint advances more than preload_deg.
  double hold_force = 10.0;          // N
  double squeeze_force = 2.0;        // N per touching finger (0: no squeeze, a rigid cage)
  double thumb_squeeze_force = -1.0;  // N for the thumb, which opposes the fingers (< 0: squeeze_force)
  double preload_deg = 5.0;          // deg, largest squeeze advance of a joint (position preload)
  // m: bullet's skin acts where a collider meets the object's hull, kWorldHullMargin (0.5 mm)
  // outside its exact surface. >= 0: a finger of the closed posture that comes closer to the
  // object than that by more than this is opened (its closing ratios, 0.25 deg steps) until its
  // capsules clear the hull, so that the grip comes from the squeeze alone and not from an
  // overlap's skin springs (the squeeze's preload counts the gap it then has to go: issue 18
  // item 3); the planner holds with 0. < 0 (the default): held as given (the mechanics
  // fixtures' wraps overlap by up to 4.4 mm at a finger, and their palms are not seated)
  double max_start_overlap = -1.0;
  // the position preload's per-finger forces: true, each finger's share of the largest squeeze
  // the closed contacts can balance (planner/contact_forces.h: no net force or torque on the
  // object, in the friction cones, each finger within its squeeze force, the palm pushing
  // back), so that the preload does not push the object out; false, each finger its squeeze
  // force
  bool balanced_squeeze = true;
  // the muscle grip (finger_stiffness > 0; docs/physics.md "The grip"): every
  // joint is an implicit spring of stiffness k_tip x lever^2 (N m/rad; lever: the joint to its
  // fingertip, so that a fingertip pushed along its flexion feels about k_tip N/m), with
  // k_tip = finger_stiffness + finger_stiffening x the finger's squeeze force, and damping
  // finger_damping_time x that. the fingers first advance onto the object (until bullet's skin
  // acts, contact_slop deep), then the joints press the largest squeeze their contacts can
  // balance (planner/contact_forces.h) within each finger's squeeze force: the grip comes from
  // the joint torques, the skin only compresses under it. finger_stiffness 0 (the default):
  // stiff motors and the position preload above. an option, not the default: it throws light
  // pinches out (measurements in docs/physics.md)
  double finger_stiffness = 0.0;     // N/m at the fingertip (0: the position preload)
  double finger_stiffening = 50.0;   // 1/m: N/m more per N of squeeze
  double finger_damping_time = 0.02;  // s (damping / stiffness)
  double contact_stiffness = 2000.0;  // N/m of the skin (0: rigid contacts); fingertip pulp ~1-3 N/mm
  double contact_damping = 10.0;      // N s/m of the skin
  // m: overlaps up to this are not pushed apart (bullet's linear slop: a contact acts from this
  // depth on). the planner accepts 1 mm of skin overlap and the object's hulls carry a 0.5 mm
  // margin, so a valid grasp starts up to 1.5 mm deep in bullet's geometry; without the slop
  // the solver pushes those overlaps out at erp x depth / dt (~50 mm/s) and moves light
  // objects 4-8 mm. < 0 (the default): 1.5 mm with the muscle grip (its fingers first advance
  // to that depth), 0 with the position preload (whose preload would not reach the skin)
  double contact_slop = -1.0;
  double torsional_friction = 0.002;  // m: spinning torque limit = this x normal force
  double rolling_friction = 0.002;    // m: rolling torque limit = this x normal force
  double min_joint_torque = 0.05;  // N m
  // protocol (times in s of simulated time)
  double settle_time = 0.25;   // gravity off, motors squeeze; then the reference pose is taken
  // settling succeeds when the object stayed within these bounds of its start pose (the squeeze
  // may shift it into its equilibrium) and is at rest at the end: its mean speed over the last
  // rest_window below the speed bounds (m, deg, m/s, deg/s)
  double settle_max_translation = 0.02;
  double settle_max_rotation_deg = 20.0;
  double settle_max_speed = 0.02;
  double settle_max_angular_speed_deg = 20.0;
  double gravity_time = 0.5;   // per gravity direction, 1 g = |gravity|
  double gravity = 9.81;       // m/s^2
  // the ramps (gravity off) rise from 0 and end at the first threshold crossing (the
  // breakaway) or at their maximum, the cap: a ramp still held there ends held and capped,
  // held_value = max_value ("held at >= max_value"). the caps: max_force (N) and max_torque
  // (N m) when > 0; 0 (the default) takes 50 x the object's weight m g for the forces and the
  // weakest direction's wrench scale, and 50 m g L for the torques (L: the object's largest
  // distance from its centre of mass to a vertex), the physical limit of issue 19 (no person
  // holds 50 times an object's weight by its grip). a ramp rises linearly over its time to twice
  // its predicted breakaway (DisturbanceResult::predicted), then, still held, over the same
  // time to the cap: the load is resolved on the scale of the breakaway (docs/physics.md)
  double ramp_time = 0.5;         // s per segment, force ramps and the weakest-direction ramp
  double torque_ramp_time = 0.5;  // s per segment, torque ramps (0: ramp_time)
  // s: the time step of the force, torque and weakest-direction ramps (the settling and the
  // gravity runs step at world.time_step): at 1/240 s the tilting torques of a wrap were up to
  // 15% from their converged values, at 1/480 s within 4% of those at 1/960 s (test
  // GraspPhysicsMechanics.BreakawayMovesLessThanTenPercentWithTheStepOrTheIterations)
  double ramp_time_step = 1.0 / 480.0;
  double max_force = 0.0;         // N, cap of the force ramps and scale cap of the weakest ramp (0: 50 m g)
  double max_torque = 0.0;        // N m, cap of the torque ramps (0: 50 m g L)
  // failure: the object moves more than this relative to the hand
  double max_translation = 0.005;  // m
  double max_rotation_deg = 5.0;
  bool gravity_tests = true, force_ramps = true, torque_ramps = true, weakest_direction = true;
  // with the force ramps, 8 more along the cube's diagonals (+-1, +-1, +-1) / sqrt(3), after the
  // weakest direction (the force ramps' cap and time)
  bool diagonal_ramps = true;
  // speed (docs/physics.md "Speed"). a gravity run ends early, held, once the object is at
  // rest: after rest_min_time (s), when its largest displacement plus 3x the drift over the
  // last rest_window (s) extrapolated over the rest of the run stays below half the thresholds
  bool stop_at_rest = true;
  double rest_min_time = 0.15;
  double rest_window = 0.05;
  // bullet's solver stops iterating when the largest squared velocity correction of an
  // iteration is below this ((m/s)^2; 0: always solver_iterations); warm_start reuses the
  // previous step's multibody contact and motor impulses (SOLVER_USE_ARTICULATED_WARMSTARTING)
  double solver_residual = 1e-10;
  bool warm_start = true;
  double warm_start_factor = 0.85;    // of the warm start (bullet's default 0.85), in [0, 1]
  // warm start of the friction rows too (0: off), in [0, 1]; off by default: it did not allow
  // fewer iterations and changed gravity outcomes both ways on the bench (docs/physics.md "Speed")
  double friction_warm_start = 0.0;
  // the joint motors as one-sided rows (the same numbers as bullet's btMultiBodyJointMotor,
  // ~8% fewer instructions; false: bullet's motors, for comparison; docs/physics.md "Speed")
  bool one_sided_motors = true;
  // the solver's iterations on compact rows that leave out the exact zeros of bullet's rows
  // (the same numbers bit for bit, 0.65x the CPU; false: bullet's own iterations, for
  // comparison; docs/physics.md "Speed")
  bool compact_solver = true;
  // the hand as one multibody per finger chain (HandBodyOptions::chains: the same dynamics,
  // each solver row spans one finger's joints; bench outcomes identical, ~1.5x less CPU;
  // false: the whole hand as one multibody, for comparison; docs/physics.md "Speed")
  bool hand_chains = true;
  // the disturbance runs are independent (each starts from the settled state in a Bullet world
  // of its own) and run on up to this many threads (>= 1); the numbers do not depend on it
  int threads = 2;
  QualityOptions quality;  // for the weakest direction; mu is set to the combined friction
};

enum class DisturbanceKind { kGravity, kForce, kTorque, kWrench };
const char* disturbance_kind_name(DisturbanceKind k);

struct DisturbanceResult {
  DisturbanceKind kind = DisturbanceKind::kGravity;
  std::string name;  // "gravity -z", "force +x", "torque -y", "weakest"
  Eigen::Vector3d direction_W = Eigen::Vector3d::Zero();  // gravity, force or torque axis
  Eigen::Matrix<double, 6, 1> wrench_W = Eigen::Matrix<double, 6, 1>::Zero();  // weakest: (f, tau) per unit
  bool held = false;         // never moved beyond the thresholds
  double held_value = 0.0;   // N (gravity: m g when held, else 0; force; wrench scale) or N m
  double max_value = 0.0;    // the ramp's end value (gravity: m g)
  double translation = 0.0;  // m, largest displacement of the object seen relative to the hand
  double rotation_deg = 0.0;
  double fail_time = -1.0;   // s into the run at which a threshold was exceeded, -1 if held
  double run_time = 0.0;     // s of simulated time the run took
  bool stopped_at_rest = false;  // a gravity run ended early at rest (HoldOptions::stop_at_rest)
  bool capped = false;           // a ramp held to its end: the breakaway is above max_value
  // the analytic breakaway along this run's load (planner/contact_forces.h): the largest load
  // that the settled contacts, within their settled normal forces and friction cones
  // (soft-finger), can balance; N (force, gravity: along the gravity direction), N m (torque),
  // the wrench scale (weakest). NaN when it could not be computed (no contacts, solver failed),
  // +inf when unbounded
  double predicted = std::numeric_limits<double>::quiet_NaN();
  // the L1 bound: epsilon x the settled total normal force (N; x the quality's torque scale L
  // for a torque, N m), the disturbance every direction resists by the L1 grasp wrench space;
  // NaN without a quality (weakest_direction off, or no contacts)
  double predicted_l1 = std::numeric_limits<double>::quiet_NaN();
  double wall_ms = 0.0;          // wall time of the run (its world included)
};

struct HoldResult {
  Eigen::VectorXd q_closed;
  double mass = 0.0;  // kg
  MassProperties mass_properties;  // valid when the mesh is closed (else volume 0)
  int convex_pieces = 0;
  double friction = 0.0;  // combined coefficient bullet uses
  // settling under the squeeze (gravity off)
  bool settled = false;  // the object stayed within the thresholds while the fingers squeezed
  double settle_translation = 0.0, settle_rotation_deg = 0.0;  // largest during settling
  double settle_speed = 0.0, settle_angular_speed_deg = 0.0;    // at the end, mean over rest_window (m/s, deg/s)
  // the settled state every run starts from: the object's pose (world) and the hand's posture
  Eigen::Isometry3d X_WO_settled = Eigen::Isometry3d::Identity();
  Eigen::VectorXd q_settled;
  std::vector<WorldContact> contacts;  // after settling, with normal forces (N)
  double grip_force = 0.0;             // sum of the contact normal forces after settling, N
  // the muscle grip's planned squeeze: the finger contacts' normal forces of the internal
  // squeeze the joints press (N, summed), and the status of its program ("ok", "unbounded",
  // "failed"; empty when nothing was pressed)
  double squeeze_force = 0.0;
  std::string squeeze_status;
  std::optional<QualityResult> quality;  // from the closed grasp's contacts (weakest direction)
  std::vector<DisturbanceResult> results;
  // overall
  int gravity_held = 0;               // of 6
  bool holds_gravity_all = false;
  double min_force_held = 0.0;        // N over the six force ramps
  double min_torque_held = 0.0;       // N m over the six torque ramps
  double weakest_held = 0.0;          // wrench scale along the weakest direction
  // min over the force and torque ramps of held / max: 1 = everything held to the end
  double min_ramp_fraction = 0.0;
  double wall_ms = 0.0;    // the whole hold test
  double settle_ms = 0.0;  // of which the setup and settling (before the runs)
  std::vector<std::string> warnings;
};

// the hold test of the closed posture q_closed of `model` at X_WH on `object` at X_WO
// (contacts_closed: the closed grasp's contacts, which the squeeze presses and the weakest
// direction uses; may be empty: then the links within 1 mm of the object in the exact geometry
// (hand_clearance.h) are pressed and the contacts after settling give the weakest direction). Deterministic: a fresh Bullet world per call, reset
// to the settled state between directions. Throws InputError for an open mesh without an
// explicit mass, bad sizes or options.
HoldResult hold_test(const HandModel& model, const Eigen::Isometry3d& X_WH, const Eigen::VectorXd& q_closed,
                     const TriangleMesh& object, const Eigen::Isometry3d& X_WO,
                     const std::vector<WorldContact>& contacts_closed, const HoldOptions& options = {});

// the contacts of `model` in posture q at X_WH with `object` at X_WO from the exact geometry (no
// Bullet world): every capsule whose clearance (planner/hand_clearance.h) is at most max_gap (m)
// touches at the surface point closest to its nearest axis point, n_W into the object,
// penetration = minus the clearance, normal_force 0. hold_test presses these when it is given
// no contacts
std::vector<WorldContact> exact_contacts(const HandModel& model, const Eigen::Isometry3d& X_WH, const Eigen::VectorXd& q,
                                         const TriangleMesh& object, const Eigen::Isometry3d& X_WO, double max_gap);

// quality contacts (p, n into the object) from world contacts
std::vector<Contact> quality_contacts(const std::vector<WorldContact>& contacts);

// the whole check: a world with the static object, close_hand from q_start, then hold_test
struct GraspCheck {
  ClosedGrasp closed;
  HoldResult hold;
};
GraspCheck check_grasp(const HandModel& model, const Eigen::Isometry3d& X_WH, const Eigen::VectorXd& q_start,
                       const TriangleMesh& object, const Eigen::Isometry3d& X_WO,
                       const CloseOptions& close_options = {}, const HoldOptions& hold_options = {});

}  // namespace gs
