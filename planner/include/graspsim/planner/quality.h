// Grasp quality: the Ferrari-Canny epsilon of the L1 grasp wrench space (thesis Ch. 6,
// Eq. 6.1-6.9), computed exactly by an expanding polytope that only builds the part of the
// hull boundary nearest the origin. See docs/quality.md for the definitions, the friction
// pyramid convention, the statuses and the algorithm.
#pragma once

#include <graspsim/planner/mesh.h>

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

namespace gs {

// A point contact on the object. p and n are expressed in one common frame (usually the
// world frame W; com below must be given in the same frame).
//   p: contact position, metres.
//   n: contact normal pointing INTO the object (the direction the finger pushes). Need not be
//      exactly unit: it is normalised; a zero, tiny (|n| < 1e-9) or non-finite normal is an
//      InputError. A length differing from 1 by more than 1e-6 adds a warning.
struct Contact {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
};

struct QualityOptions {
  // Coulomb friction coefficient, finite and >= 0 (mu = 0: frictionless point contacts).
  double mu = 0.5;
  // friction pyramid edges per contact in 3-D mode, 3 <= edges <= 1024 (planar mode always
  // uses the two cone edges and ignores this value).
  int edges = 8;
  // soft-finger contacts (3-D mode): a contact also resists a torque about its normal up to
  // torsional x its normal force (m, finite >= 0; 0: point contacts). Linearised as two more
  // wrenches per contact, the unit normal force with +-torsional of torque about the normal
  // (the physics' spinning friction is the same coefficient, engine/grasp_physics.h)
  double torsional = 0.0;
  // centre of mass (torque reference point), metres. Default: the object's centroid when an
  // object is given (grasp_quality(..., object)), else the origin.
  std::optional<Eigen::Vector3d> com;
  // torque scale L (metres, finite > 0): torques are divided by L (Eq. 6.5-6.6). Default:
  // the largest distance from com to an object vertex when an object is given, else the
  // largest |p - com| over the contacts (the thesis's maximum moment arm).
  std::optional<double> torque_scale;
  // planar (2-D) grasps: 3-D wrench space (f_x, f_y, tau_z). Contacts must then have
  // n.z = 0; p.z and com.z are ignored.
  bool planar = false;
  // also compute the hull volume (GraspIt's second measure). This needs the full hull and is
  // computed with qhull (see quality_qhull.h), so it costs what a full hull costs.
  bool compute_volume = false;
};

// ok: the computation succeeded on a full-dimensional wrench set (force closure or not).
// degenerate: the wrench set does not span the wrench space (too few contacts, flat or
//   collinear contacts, frictionless antipodal pairs, ...): the origin cannot be interior,
//   epsilon = 0 is the right answer and force_closure = false.
// failed: the computation itself failed (iteration limit, inconsistent numerics, qhull
//   error); epsilon and signed_distance are then NaN and must not be used.
enum class QualityStatus { kOk, kDegenerate, kFailed };

// "ok", "degenerate", "failed"
const char* to_string(QualityStatus status);

struct QualityResult {
  QualityStatus status = QualityStatus::kFailed;
  // radius of the largest origin-centred ball inside the hull of the wrenches; 0 when the
  // grasp is not force closure (also when the origin lies on the hull boundary).
  double epsilon = 0.0;
  // min over unit directions u of h(u) = max_i u.w_i: the distance from the origin to the
  // hull boundary when the origin is inside (= epsilon), minus the distance from the origin
  // to the hull when it is outside, 0 when it lies on the boundary (or in a flat hull).
  double signed_distance = 0.0;
  // the origin is strictly inside the hull (epsilon > 0)
  bool force_closure = false;
  // hull volume (in wrench-space units^dim), only when requested; 0 for a flat hull
  std::optional<double> volume;
  // unit vector u (size dim) minimising h(u): the outward normal of the nearest hull facet
  // when the origin is inside, the direction from the nearest hull point to the origin when
  // it is outside, a normal of the flat wrench set when degenerate. The grasp can apply at
  // most signed_distance along u. Empty when failed.
  Eigen::VectorXd weakest_direction;
  int dimension = 0;     // 6, or 3 in planar mode
  int rank = 0;          // affine dimension of the wrench set (== dimension unless degenerate)
  int num_wrenches = 0;  // wrench points (contacts * edges)
  Eigen::Vector3d com = Eigen::Vector3d::Zero();  // reference point used (grasp_quality)
  double torque_scale = 0.0;                      // L used (grasp_quality), metres
  std::string message;                            // why degenerate / failed; empty when ok
  std::vector<std::string> warnings;  // e.g. open mesh centroid, normalised normals, volume
  double time_ms = 0.0;               // wall time of the call
  int support_queries = 0;            // diagnostics of the exact solver
  int facets_created = 0;
};

// The grasp's reference point and torque scale from the object (issue item 2).
struct ObjectReference {
  Eigen::Vector3d com = Eigen::Vector3d::Zero();  // metres, frame of the mesh vertices
  double torque_scale = 0.0;  // largest distance from com to a vertex, metres
  bool closed = false;        // closed mesh: volume centroid; open: area centroid
  std::vector<std::string> warnings;
};

// com = volume centroid of a closed mesh (uniform density), area centroid of an open mesh
// (with a warning); L = max |v - com| over the vertices. A closed mesh with (near) zero or
// negative volume (inverted or flat) also falls back to the area centroid with a warning.
// Throws InputError for a mesh without vertices or triangles.
ObjectReference object_reference(const TriangleMesh& object);

// The wrench construction (issue items 1 and 4), in the order contact-major, edge-minor.
// 3-D: t1 = normalize(n x a), a the coordinate axis with the smallest |n.a| (the first on
// ties), t2 = n x t1, f_j = n + mu (cos(2 pi j/m) t1 + sin(2 pi j/m) t2), j = 0..m-1,
// w_j = (f_j, (r x f_j)/L), r = p - com. Planar: t = (-n_y, n_x), f_0 = n + mu t,
// f_1 = n - mu t, w = (f_x, f_y, (r_x f_y - r_y f_x)/L).
struct GraspWrenches {
  std::vector<Eigen::VectorXd> wrenches;  // each of size 6 (planar: 3)
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  double torque_scale = 0.0;
  std::vector<std::string> warnings;
};

// Throws InputError (naming the contact index or option and quoting the value) for: no
// contacts, non-finite p/n/com, zero normal, planar normal with n.z != 0, mu < 0 or not
// finite, edges out of range, torque_scale not finite > 0. When the default L would be 0
// (every contact at com) L = 1 m is used with a warning.
GraspWrenches grasp_wrenches(const std::vector<Contact>& contacts,
                             const QualityOptions& options);

// Epsilon, signed distance, force closure, weakest direction (and volume on request) of a
// grasp; com/L from options or the defaults without an object. Throws InputError as
// grasp_wrenches does; numerical trouble is reported as status kFailed, never thrown.
QualityResult grasp_quality(const std::vector<Contact>& contacts,
                            const QualityOptions& options = {});

// As above with com/L defaults taken from the object (object_reference), unless given in
// options; the object's warnings are copied into the result.
QualityResult grasp_quality(const std::vector<Contact>& contacts,
                            const QualityOptions& options, const TriangleMesh& object);

// The same measures for the convex hull of given wrench points, all of size 6 or all of
// size 3 (any units; tolerances are relative to the largest |w|). Throws InputError for an
// empty set, mixed or other sizes, or non-finite entries.
QualityResult wrench_hull_quality(const std::vector<Eigen::VectorXd>& wrenches,
                                  bool compute_volume = false);

}  // namespace gs
