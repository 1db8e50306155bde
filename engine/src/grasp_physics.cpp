// grasp_physics.h: the kinematic closing, the placing of the open hand, the object's convex
// pieces, and the hold test (settling, the squeeze, gravity runs, breakaway ramps and their
// analytic prediction)
#include <graspsim/engine/grasp_physics.h>

#include <graspsim/planner/contact_forces.h>
#include <graspsim/planner/error.h>
#include <graspsim/planner/finger_chains.h>
#include <graspsim/planner/format.h>
#include <graspsim/planner/hand_clearance.h>
#include <graspsim/planner/kinematics.h>
#include <graspsim/planner/mesh_cache.h>
#include <graspsim/planner/mesh_distance.h>
#include <graspsim/planner/mesh_properties.h>
#include <graspsim/planner/units.h>

#include <btBulletDynamicsCommon.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <LinearMath/btConvexHullComputer.h>

#include "phys_solver.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <functional>
#include <map>
#include <memory>
#include <numbers>
#include <sstream>
#include <thread>
#include <tuple>

namespace gs {
namespace {


// ---------------------------------------------------------------------------------------------
// convex pieces

// hull vertices and volume of a point set (bullet's exact hull computer)
struct PhysHull {
  std::vector<Eigen::Vector3d> vertices;
  double volume = 0.0;
};

PhysHull phys_hull(const std::vector<Eigen::Vector3d>& pts) {
  PhysHull h;
  if (pts.size() < 4) return h;
  btConvexHullComputer c;
  c.compute(pts[0].data(), static_cast<int>(sizeof(Eigen::Vector3d)), static_cast<int>(pts.size()), 0.0, 0.0);
  for (int i = 0; i < c.vertices.size(); ++i)
    h.vertices.emplace_back(c.vertices[i].x(), c.vertices[i].y(), c.vertices[i].z());
  if (h.vertices.empty()) return h;
  Eigen::Vector3d o = Eigen::Vector3d::Zero();
  for (const auto& v : h.vertices) o += v;
  o /= static_cast<double>(h.vertices.size());
  // faces are counter-clockwise edge loops seen from outside: fan triangles give the volume
  for (int f = 0; f < c.faces.size(); ++f) {
    const btConvexHullComputer::Edge* e0 = &c.edges[c.faces[f]];
    const btConvexHullComputer::Edge* e = e0->getNextEdgeOfFace();
    const Eigen::Vector3d a = h.vertices[e0->getSourceVertex()] - o;
    while (e->getNextEdgeOfFace() != e0) {
      const Eigen::Vector3d b = h.vertices[e->getSourceVertex()] - o;
      const Eigen::Vector3d d = h.vertices[e->getTargetVertex()] - o;
      h.volume += a.dot(b.cross(d)) / 6.0;
      e = e->getNextEdgeOfFace();
    }
  }
  h.volume = std::abs(h.volume);
  return h;
}

// at most max_points hull vertices: the extreme vertex along each of max_points directions
// spread evenly over the sphere (a Fibonacci lattice). bullet's hull collider costs O(points)
// per support query; a 8k-vertex scanned ball made a hold test 10x slower. the dropped
// vertices lie within r (1 - cos(theta / 2)) of the reduced hull, theta ~ sqrt(4 pi / n): for
// n = 256 and a 33 mm ball about 0.2 mm.
std::vector<Eigen::Vector3d> phys_reduce(const std::vector<Eigen::Vector3d>& v, size_t max_points) {
  if (v.size() <= max_points) return v;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : v) c += p;
  c /= static_cast<double>(v.size());
  std::vector<char> used(v.size(), 0);
  std::vector<Eigen::Vector3d> out;
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (size_t k = 0; k < max_points; ++k) {
    const double z = 1.0 - 2.0 * (static_cast<double>(k) + 0.5) / static_cast<double>(max_points);
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const Eigen::Vector3d d(r * std::cos(golden * k), r * std::sin(golden * k), z);
    size_t best = 0;
    double best_h = -1e300;
    for (size_t i = 0; i < v.size(); ++i) {
      const double h = d.dot(v[i] - c);
      if (h > best_h) {
        best_h = h;
        best = i;
      }
    }
    if (!used[best]) {
      used[best] = 1;
      out.push_back(v[best]);
    }
  }
  return out;
}

// the decomposition itself (object_convex_pieces caches it)
std::vector<std::vector<Eigen::Vector3d>> phys_convex_pieces(const TriangleMesh& mesh,
                                                             const ConvexPiecesOptions& options) {
  if (mesh.vertices.empty() || mesh.triangles.empty())
    throw InputError("object mesh '" + mesh.name + "' is empty: no convex pieces");
  if (options.cells < 2 || options.cells > 64)
    throw InputError("convex pieces: cells " + std::to_string(options.cells) + " must be in 2..64");
  if (!(options.thickness_fraction > 0.0) || !(options.max_thickness > 0.0) ||
      !(options.convex_ratio > 0.0 && options.convex_ratio <= 1.0))
    throw InputError("convex pieces: thickness_fraction and max_thickness must be > 0, convex_ratio in (0, 1]");
  const MeshProperties props = *shared_mesh_properties(mesh);
  const PhysHull whole = phys_hull(mesh.vertices);
  // nearly convex: one piece
  if (props.closed && whole.volume > 0.0 && props.signed_volume >= options.convex_ratio * whole.volume)
    return {phys_reduce(whole.vertices, 256)};

  // cut the surface into grid cells by triangle centroid; thicken each cell's patch inward
  const double h = std::max(props.max_extent, 1e-6) / options.cells;
  const double thickness = std::min(options.max_thickness, options.thickness_fraction * h);
  std::map<std::tuple<int, int, int>, std::vector<int>> cells;  // ordered: deterministic
  for (int t = 0; t < static_cast<int>(mesh.triangles.size()); ++t) {
    const Eigen::Vector3i& tri = mesh.triangles[t];
    const Eigen::Vector3d c = (mesh.vertices[tri[0]] + mesh.vertices[tri[1]] + mesh.vertices[tri[2]]) / 3.0;
    const Eigen::Vector3d g = (c - props.bbox_min) / h;
    cells[{static_cast<int>(std::floor(g.x())), static_cast<int>(std::floor(g.y())),
           static_cast<int>(std::floor(g.z()))}]
        .push_back(t);
  }
  std::shared_ptr<const MeshDistance> dist;
  if (props.closed) dist = shared_mesh_distance(mesh);
  std::vector<std::vector<Eigen::Vector3d>> pieces;
  // the patch's vertices once each (a vertex is shared by ~6 triangles; the hull computer's
  // cost grows with its input), in the order of first use
  std::vector<int> stamp(mesh.vertices.size(), -1);
  int cell_index = 0;
  for (const auto& [key, tris] : cells) {
    std::vector<Eigen::Vector3d> pts;
    Eigen::Vector3d n_sum = Eigen::Vector3d::Zero(), p_sum = Eigen::Vector3d::Zero();
    double a_sum = 0.0;
    for (int t : tris) {
      const Eigen::Vector3i& tri = mesh.triangles[t];
      const Eigen::Vector3d a = mesh.vertices[tri[0]], b = mesh.vertices[tri[1]], c = mesh.vertices[tri[2]];
      const Eigen::Vector3d n2 = (b - a).cross(c - a);
      n_sum += n2;
      p_sum += n2.norm() * (a + b + c) / 3.0;
      a_sum += n2.norm();
      for (int k = 0; k < 3; ++k) {
        if (stamp[static_cast<size_t>(tri[k])] == cell_index) continue;
        stamp[static_cast<size_t>(tri[k])] = cell_index;
        pts.push_back(mesh.vertices[static_cast<size_t>(tri[k])]);
      }
    }
    ++cell_index;
    if (!(a_sum > 0.0) || n_sum.norm() < 1e-12 * a_sum) {
      // a closed little pocket or degenerate patch: its own hull
      const PhysHull ph = phys_hull(pts);
      if (ph.vertices.size() >= 4) pieces.push_back(ph.vertices);
      continue;
    }
    // inset along the patch's mean inward normal; thinner where a closed solid is thin
    const Eigen::Vector3d n_in = -n_sum.normalized();
    const Eigen::Vector3d centre = p_sum / a_sum;
    double t_cell = thickness;
    if (dist) {
      for (int k = 0; k < 3 && !dist->inside(centre + t_cell * n_in); ++k) t_cell *= 0.5;
    }
    const size_t n_surface = pts.size();
    for (size_t k = 0; k < n_surface; ++k) pts.push_back(pts[k] + t_cell * n_in);
    const PhysHull ph = phys_hull(pts);
    if (ph.vertices.size() >= 4) pieces.push_back(ph.vertices);
  }
  if (pieces.empty()) return {phys_reduce(whole.vertices, 256)};
  for (auto& p : pieces) p = phys_reduce(p, 64);
  return pieces;
}

bool phys_same_pieces_options(const ConvexPiecesOptions& a, const ConvexPiecesOptions& b) {
  return a.cells == b.cells && a.thickness_fraction == b.thickness_fraction && a.max_thickness == b.max_thickness &&
         a.convex_ratio == b.convex_ratio;
}
}  // namespace

std::vector<std::vector<Eigen::Vector3d>> object_convex_pieces(const TriangleMesh& mesh,
                                                               const ConvexPiecesOptions& options) {
  // the pieces of the last meshes asked for with the default options, by content (a plan's
  // hold tests and its prefetch while the hand closes ask for the same object's); others each time
  using Pieces = const std::vector<std::vector<Eigen::Vector3d>>;
  if (!phys_same_pieces_options(options, ConvexPiecesOptions{})) return phys_convex_pieces(mesh, options);
  return *mesh_cached<Pieces>(mesh, [&](const TriangleMesh& m) {
    return std::make_shared<Pieces>(phys_convex_pieces(m, options));
  });
}

// ---------------------------------------------------------------------------------------------
// closing

namespace {

// the flexion chains of every finger (finger_chains.h) with the links they move
struct PhysChain : FingerChain {
  std::vector<int> links;  // links of the finger that carry capsules (moved by some joint)
};

std::array<PhysChain, kNumFingers> phys_chains(const HandModel& m, const ClosingCoupling& c) {
  std::array<PhysChain, kNumFingers> chains;
  const auto flex = finger_flexion_chains(m, c);
  for (size_t f = 0; f < flex.size(); ++f) static_cast<FingerChain&>(chains[f]) = flex[f];
  for (const HandCapsule& cap : m.capsules) {
    if (cap.link < 0) continue;
    PhysChain& ch = chains[static_cast<int>(m.joint_finger[cap.link])];
    bool moved = false;
    for (int j : ch.joints) moved |= joint_moves_link(m.tree, j, cap.link);
    if (moved && std::find(ch.links.begin(), ch.links.end(), cap.link) == ch.links.end()) ch.links.push_back(cap.link);
  }
  return chains;
}

// sample points along a capsule's axis (link frame), spacing <= 4 mm
std::vector<Eigen::Vector3d> phys_capsule_samples(const HandCapsule& c) {
  const double len = (c.p1_L - c.p0_L).norm();
  const int n = std::max(2, static_cast<int>(std::ceil(len / 0.004)) + 1);
  std::vector<Eigen::Vector3d> s;
  for (int i = 0; i < n; ++i) s.push_back(c.p0_L + (c.p1_L - c.p0_L) * (static_cast<double>(i) / (n - 1)));
  return s;
}

// the geometry needed to measure the gap of every link to the object
struct PhysGapModel {
  const HandModel* model = nullptr;
  const MeshDistance* dist = nullptr;
  Eigen::Isometry3d X_OH = Eigen::Isometry3d::Identity();  // hand frame in the object frame
  std::vector<std::vector<std::pair<std::vector<Eigen::Vector3d>, double>>> link_samples;  // per link
  bool closed = false;

  // signed gap (m) of link's capsules to the object; exact signed distances when `signed_`
  double gap(const KinematicState& st, int link, bool signed_) const {
    double g = 1e300;
    for (const auto& [pts, r] : link_samples[link]) {
      for (const auto& p_L : pts) {
        const Eigen::Vector3d p_O = X_OH * point_position(st, link, p_L);
        double d;
        if (signed_ && closed) d = dist->query(p_O).signed_distance;
        else d = dist->distance(p_O, g + r);
        g = std::min(g, d - r);
      }
    }
    return g;
  }
  // farthest distance from joint j's origin to link's capsules (bounds point speed per rad)
  double reach(const KinematicState& st, int joint, int link) const {
    const Eigen::Vector3d o = st.X_BJ[joint].translation();
    double r = 0.0;
    for (const auto& [pts, rad] : link_samples[link])
      for (const auto& p_L : pts) r = std::max(r, (point_position(st, link, p_L) - o).norm() + rad);
    return r;
  }
};

}  // namespace

Eigen::VectorXd open_hand_posture(const HandModel& model) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.num_joints());
  for (int j = 0; j < model.num_joints(); ++j) {
    const std::string& l = model.labels[j];
    if (l == "thumb_cmc_abduction") q[j] = 50.0 * kDeg;
    else if (l == "thumb_cmc_rotation") q[j] = 45.0 * kDeg;
    else if (l.find("mcp_flexion") != std::string::npos && model.joint_finger[j] != Finger::kThumb) q[j] = 5.0 * kDeg;
  }
  return model.clamp(q);
}

ClosedGrasp close_hand(World& world, int hand, int object, const Eigen::VectorXd& q_start,
                       const CloseOptions& options) {
  const HandModel& model = world.hand_model(hand);
  const int n = model.num_joints();
  if (q_start.size() != n)
    throw InputError("close_hand: start posture has " + std::to_string(q_start.size()) + " angles, the hand has " +
                     std::to_string(n));
  if (!(options.max_step_deg > 0.0) || !(options.touch_tolerance > 0.0) || options.max_iterations < 1)
    throw InputError("close_hand: max_step_deg and touch_tolerance must be > 0, max_iterations >= 1");
  world.set_hand_posture(hand, q_start);  // validates the limits

  PhysGapModel gm;
  gm.model = &model;
  gm.dist = &world.object_distance(object);
  gm.closed = gm.dist->closed();
  gm.X_OH = world.object_pose(object).inverse() * world.hand_pose(hand);
  gm.link_samples.resize(n);
  for (const HandCapsule& c : model.capsules)
    if (c.link >= 0) gm.link_samples[c.link].push_back({phys_capsule_samples(c), c.radius});

  ClosedGrasp out;
  out.q_start = q_start;
  out.link_touches.assign(n, false);
  out.link_gap.assign(n, 1e300);
  Eigen::VectorXd q = q_start;
  const auto chains = phys_chains(model, options.coupling);
  const double tol = options.touch_tolerance;
  KinematicState st;

  for (int f = 0; f < kNumFingers; ++f) {
    const PhysChain& ch = chains[f];
    if (ch.joints.empty()) continue;
    // chain joint k is a finger's DIP (its third flexion joint), which follows its PIP
    auto is_dip = [&](size_t k) { return f != static_cast<int>(Finger::kThumb) && k == 2 && ch.joints.size() == 3; };
    std::vector<bool> active(ch.joints.size(), true);
    std::vector<bool> touched(n, false);
    // a finger whose links penetrate at the start (the database shape on an object a little
    // larger than the one it was made for) first opens, in the coupling ratios and in steps
    // of max_step_deg / 2, until none of its links penetrates by more than the touch
    // tolerance or its joints reach their lower limits: the physics must not start from an
    // overlap (it throws the object out, docs/physics.md). exact signed gaps
    auto deepest = [&]() {
      forward_kinematics(model.tree, q, &st);
      double worst = 0.0;
      int worst_link = -1;
      for (int l : ch.links) {
        const double g = gm.gap(st, l, true);
        if (-g > worst) {
          worst = -g;
          worst_link = l;
        }
      }
      return std::make_pair(worst, worst_link);
    };
    const auto [pen0, link0] = deepest();
    if (pen0 > tol) {
      double opened = 0.0;
      double pen = pen0;
      for (int it = 0; it < options.max_iterations && pen > tol; ++it) {
        if (!flex_finger(model, ch, -0.5 * options.max_step_deg * kDeg, &q)) break;
        opened += 0.5 * options.max_step_deg;
        pen = deepest().first;
      }
      std::ostringstream os;
      os << "link " << model.tree.joints[link0].name << " (" << model.labels[link0] << ") penetrates the object by "
         << pen0 * 1000.0 << " mm at the start posture: the " << finger_name(static_cast<Finger>(f))
         << " opened by " << opened << " deg of its closing parameter";
      if (pen > tol) os << ", still " << pen * 1000.0 << " mm in";
      out.warnings.push_back(os.str());
    }
    // a finger that does not close keeps its (opened) posture
    if (!options.fingers[f]) continue;
    // links that already touch at the start (exact signed gaps)
    forward_kinematics(model.tree, q, &st);
    for (int l : ch.links)
      if (gm.gap(st, l, true) <= tol) touched[l] = true;
    for (int it = 0; it < options.max_iterations; ++it) {
      // a joint stops when its link or a link beyond it touches, or at its upper limit
      for (size_t k = 0; k < ch.joints.size(); ++k) {
        const int j = ch.joints[k];
        if (q[j] >= model.tree.joints[j].upper - 1e-12) active[k] = false;
        if (is_dip(k) && q[j] >= options.coupling.max_dip_over_pip * std::max(q[ch.joints[1]], 0.0)) active[k] = false;
        for (int l : ch.links)
          if (touched[l] && joint_moves_link(model.tree, j, l)) active[k] = false;
      }
      if (std::none_of(active.begin(), active.end(), [](bool a) { return a; })) break;
      // conservative step: no point of a moving link travels farther than its gap
      forward_kinematics(model.tree, q, &st);
      double ds = options.max_step_deg * kDeg;
      bool moving = false;
      for (int l : ch.links) {
        double v = 0.0;  // m per rad of the closing parameter
        for (size_t k = 0; k < ch.joints.size(); ++k)
          if (active[k] && joint_moves_link(model.tree, ch.joints[k], l))
            v += ch.ratio[k] * gm.reach(st, ch.joints[k], l);
        if (v <= 0.0) continue;
        moving = true;
        const double g = gm.gap(st, l, false);
        ds = std::min(ds, std::max(g - 0.5 * tol, 0.0) / v);
      }
      if (!moving) break;
      std::vector<double> before_step(ch.joints.size());
      for (size_t k = 0; k < ch.joints.size(); ++k) before_step[k] = q[ch.joints[k]];
      for (size_t k = 0; k < ch.joints.size(); ++k) {
        if (!active[k]) continue;
        const int j = ch.joints[k];
        q[j] = std::min(model.tree.joints[j].upper, q[j] + ch.ratio[k] * ds);
        if (is_dip(k)) q[j] = std::min(q[j], std::max(before_step[k], options.coupling.max_dip_over_pip * q[ch.joints[1]]));
      }
      ++out.iterations;
      forward_kinematics(model.tree, q, &st);
      for (int l : ch.links)
        if (!touched[l] && gm.gap(st, l, false) <= tol) touched[l] = true;
    }
    for (int l : ch.links) out.link_touches[l] = out.link_touches[l] || touched[l];
  }

  // the result: gaps, contacts and penetration at the closed posture
  forward_kinematics(model.tree, q, &st);
  for (int l = 0; l < n; ++l) {
    if (gm.link_samples[l].empty()) continue;
    out.link_gap[l] = gm.gap(st, l, true);
    if (out.link_gap[l] <= options.touch_tolerance) out.link_touches[l] = true;
  }
  for (int l = 0; l < n; ++l) {
    if (!out.link_touches[l]) continue;
    ++out.touching_links;
    out.finger_touches[static_cast<int>(model.joint_finger[l])] = true;
  }
  out.q = q;
  world.set_hand_posture(hand, q);
  out.contacts = world_contacts(world, hand, object);
  for (const WorldContact& c : out.contacts) out.palm_touches = out.palm_touches || c.link < 0;
  out.penetration = world_penetration(world, hand, object);
  for (int l = 0; l < n; ++l)
    if (!gm.link_samples[l].empty()) out.max_penetration = std::max(out.max_penetration, -out.link_gap[l]);
  return out;
}

Eigen::Isometry3d place_hand(const HandModel& model, const Eigen::VectorXd& q, const TriangleMesh& object,
                             const Eigen::Isometry3d& X_WO, const Eigen::Vector3d& approach_W, double roll_rad,
                             const Eigen::Vector3d& offset_W, double clearance) {
  if (!(approach_W.norm() > 1e-9) || !approach_W.allFinite())
    throw InputError("place_hand: the approach direction must be a non-zero vector");
  if (q.size() != model.num_joints())
    throw InputError("place_hand: posture has " + std::to_string(q.size()) + " angles, the hand has " +
                     std::to_string(model.num_joints()));
  const Eigen::Vector3d d = approach_W.normalized();
  // hand axes: z_H = -d (the palm faces the object), x_H perpendicular, rolled about d
  Eigen::Vector3d ref = std::abs(d.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
  Eigen::Vector3d x = (ref - ref.dot(d) * d).normalized();
  x = Eigen::AngleAxisd(roll_rad, d) * x;
  const Eigen::Vector3d z = -d;
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d R;
  R << x, y, z;
  const std::shared_ptr<const MeshDistance> dist_shared = shared_mesh_distance(object);
  const MeshDistance& dist = *dist_shared;
  const bool closed = dist.closed();
  KinematicState st;
  forward_kinematics(model.tree, q, &st);
  // every collider point of the hand (capsule samples with radius, prism corners) in H
  std::vector<std::pair<Eigen::Vector3d, double>> pts_H;
  for (const HandCapsule& c : model.capsules)
    for (const auto& p : phys_capsule_samples(c)) pts_H.push_back({point_position(st, c.link, p), c.radius});
  // prism faces sampled on a barycentric grid (their corners alone miss a face's middle)
  for (const HandConvex& c : model.convexes) {
    constexpr int kSub = 8;
    for (const Eigen::Vector3i& t : c.triangles)
      for (int u = 0; u <= kSub; ++u)
        for (int v = 0; u + v <= kSub; ++v) {
          const double a = static_cast<double>(u) / kSub, b = static_cast<double>(v) / kSub;
          const Eigen::Vector3d p = (1.0 - a - b) * c.points_L[t[0]] + a * c.points_L[t[1]] + b * c.points_L[t[2]];
          pts_H.push_back({point_position(st, c.link, p), 0.0});
        }
  }
  // the palm centre (the palm's surface sample "palm_4" of the model, else the H origin)
  Eigen::Vector3d palm_H = Eigen::Vector3d::Zero();
  for (const HandSample& s : model.samples)
    if (s.name == "palm_4") palm_H = point_position(st, s.link, s.p_L);
  const MeshProperties mp = *shared_mesh_properties(object);
  const Eigen::Vector3d c_W = X_WO * (mp.volume_centroid_valid ? mp.volume_centroid : mp.area_centroid);
  const Eigen::Isometry3d X_OW = X_WO.inverse();
  auto pose_at = [&](double t) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = R;
    X.translation() = c_W + offset_W - t * d - R * palm_H;
    return X;
  };
  auto clear = [&](double t) {
    const Eigen::Isometry3d X_OH = X_OW * pose_at(t);
    for (const auto& [p, r] : pts_H) {
      const Eigen::Vector3d p_O = X_OH * p;
      if (closed && dist.inside(p_O)) return false;
      if (dist.distance(p_O, r + clearance) < r + clearance) return false;
    }
    return true;
  };
  // the first clear distance from outside (scan out, then bisect back in)
  double hi = 0.0, step = std::max(mp.max_extent, 0.01) * 0.25;
  while (!clear(hi) && hi < 4.0 * std::max(mp.max_extent, 0.01) + 0.3) hi += step;
  double lo = std::max(0.0, hi - step);
  if (hi > 0.0) {
    for (int i = 0; i < 30; ++i) {
      const double mid = 0.5 * (lo + hi);
      if (clear(mid)) hi = mid;
      else lo = mid;
    }
  }
  return pose_at(hi);
}

// ---------------------------------------------------------------------------------------------
// the hold test

const char* disturbance_kind_name(DisturbanceKind k) {
  switch (k) {
    case DisturbanceKind::kGravity: return "gravity";
    case DisturbanceKind::kForce: return "force";
    case DisturbanceKind::kTorque: return "torque";
    case DisturbanceKind::kWrench: return "wrench";
  }
  return "?";
}

std::vector<Contact> quality_contacts(const std::vector<WorldContact>& contacts) {
  std::vector<Contact> out;
  for (const WorldContact& c : contacts) {
    if (!(c.n_W.norm() > 1e-9)) continue;
    Contact k;
    k.p = c.p_W;
    k.n = c.n_W.normalized();
    out.push_back(k);
  }
  return out;
}

namespace {

// translation (m) and rotation (deg) of pose X relative to X_ref
std::pair<double, double> phys_motion(const Eigen::Isometry3d& X_ref, const Eigen::Isometry3d& X) {
  const double dp = (X.translation() - X_ref.translation()).norm();
  const Eigen::AngleAxisd aa(X_ref.linear().transpose() * X.linear());
  return {dp, std::abs(aa.angle()) / kDeg};
}

// m, the contact slop in effect (HoldOptions::contact_slop; < 0: 1.5 mm with the muscle grip,
// the planner's 1 mm of allowed overlap plus the hull margin, else 0)
double phys_contact_slop(const HoldOptions& o) {
  if (o.contact_slop >= 0.0) return o.contact_slop;
  return o.finger_stiffness > 0.0 ? 0.001 + kWorldHullMargin : 0.0;
}

// N, the squeeze force of finger f (the thumb's own, if given)
double phys_finger_force(const HoldOptions& o, int f) {
  return f == static_cast<int>(Finger::kThumb) && o.thumb_squeeze_force >= 0.0 ? o.thumb_squeeze_force : o.squeeze_force;
}

void phys_check_options(const HoldOptions& o) {
  auto pos = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      std::ostringstream os;
      os << "hold option " << name << " = " << v << " must be finite and positive";
      throw InputError(os.str());
    }
  };
  auto nonneg = [](double v, const char* name) {
    if (!(v >= 0.0) || !std::isfinite(v)) {
      std::ostringstream os;
      os << "hold option " << name << " = " << v << " must be finite and >= 0";
      throw InputError(os.str());
    }
  };
  pos(o.density, "density");
  nonneg(o.mass, "mass");
  nonneg(o.object_friction, "object_friction");
  nonneg(o.hand_friction, "hand_friction");
  nonneg(o.squeeze_force, "squeeze_force");
  if (!std::isfinite(o.thumb_squeeze_force))
    throw InputError("hold option thumb_squeeze_force must be finite (< 0: squeeze_force), got " +
                     format_number(o.thumb_squeeze_force));
  nonneg(o.hold_force, "hold_force");
  nonneg(o.preload_deg, "preload_deg");
  nonneg(o.contact_stiffness, "contact_stiffness");
  nonneg(o.contact_damping, "contact_damping");
  nonneg(o.finger_stiffness, "finger_stiffness");
  nonneg(o.finger_stiffening, "finger_stiffening");
  if (!std::isfinite(o.contact_slop)) throw InputError("hold option contact_slop is not finite");
  if (!o.one_sided_motors && o.finger_stiffness > 0.0)
    throw InputError("hold option one_sided_motors = false needs finger_stiffness = 0 (bullet's motors have no springs), got " +
                     format_number(o.finger_stiffness));
  nonneg(o.finger_damping_time, "finger_damping_time");
  nonneg(o.torsional_friction, "torsional_friction");
  nonneg(o.rolling_friction, "rolling_friction");
  nonneg(o.min_joint_torque, "min_joint_torque");
  nonneg(o.rest_min_time, "rest_min_time");
  pos(o.rest_window, "rest_window");
  nonneg(o.solver_residual, "solver_residual");
  pos(o.hand_density, "hand_density");
  nonneg(o.settle_time, "settle_time");
  pos(o.settle_max_translation, "settle_max_translation");
  pos(o.settle_max_rotation_deg, "settle_max_rotation_deg");
  pos(o.settle_max_speed, "settle_max_speed");
  pos(o.settle_max_angular_speed_deg, "settle_max_angular_speed_deg");
  pos(o.gravity_time, "gravity_time");
  pos(o.gravity, "gravity");
  pos(o.ramp_time, "ramp_time");
  pos(o.ramp_time_step, "ramp_time_step");
  if (!std::isfinite(o.max_start_overlap))
    throw InputError("hold option max_start_overlap = " + format_number(o.max_start_overlap) + " must be finite");
  nonneg(o.torque_ramp_time, "torque_ramp_time");
  nonneg(o.max_force, "max_force");
  nonneg(o.max_torque, "max_torque");
  pos(o.max_translation, "max_translation");
  pos(o.max_rotation_deg, "max_rotation_deg");
  auto unit = [](double v, const char* name) {
    if (!(v >= 0.0 && v <= 1.0)) {
      std::ostringstream os;
      os << "hold option " << name << " = " << v << " must be in [0, 1]";
      throw InputError(os.str());
    }
  };
  unit(o.warm_start_factor, "warm_start_factor");
  unit(o.friction_warm_start, "friction_warm_start");
  if (o.threads < 1 || o.threads > 64)
    throw InputError("hold option threads = " + std::to_string(o.threads) + " must be in 1..64");
}

// a joint position motor on one revolute joint of the hand: the row of bullet's
// btMultiBodyJointMotor with kp = kd = erp = 1 and target velocity 0 (the velocity that reaches
// the target in one step, impulse-limited), computed in the same order, but with the multibody
// on one side of the row only. bullet's motor puts the joint's own multibody on both sides
// (its second jacobian is zero), so every solver iteration walks the multibody's degrees of
// freedom (31 for one hand multibody, 11 for a finger chain) twice per motor row for nothing;
// here the other side is the fixed solver body. the
// numbers are the same (docs/physics.md "Speed": bench outcomes identical), the step cheaper
class PhysMotor : public btMultiBodyConstraint {
 public:
  PhysMotor(btMultiBody* body, int link)
      : btMultiBodyConstraint(body, nullptr, link, -1, 1, true, MULTIBODY_CONSTRAINT_1DOF_JOINT_MOTOR),
        parent_(body->getLink(link).m_parent) {}
  // stiffness (N m/rad) > 0 makes the row an implicit spring-damper about the target (the
  // joint torque is stiffness x (target - q) - damping x qd, up to the impulse limit; the
  // ERP/CFM form of a spring, stable for any stiffness); 0 the stiff row above
  void set(btScalar target, btScalar max_impulse, btScalar stiffness = 0, btScalar damping = 0) {
    target_ = target;
    m_maxAppliedImpulse = max_impulse;
    stiffness_ = stiffness;
    damping_ = damping;
  }
  void finalizeMultiDof() override {
    allocateJacobiansMultiDof();
    jacobianA(0)[6 + m_bodyA->getLink(m_linkA).m_dofOffset] = 1;
    m_numDofsFinalized = m_jacSizeBoth;
  }
  // the islands bullet's motor reports (its link's collider, and its parent link's): the solver
  // groups and orders constraints by them
  int getIslandIdA() const override { return island(m_linkA); }
  int getIslandIdB() const override { return island(parent_); }
  void createConstraintRows(btMultiBodyConstraintArray& rows, btMultiBodyJacobianData& data,
                            const btContactSolverInfo& info) override {
    if (m_numDofsFinalized != m_jacSizeBoth) finalizeMultiDof();
    if (m_numDofsFinalized != m_jacSizeBoth || m_maxAppliedImpulse == 0.0 || data.m_fixedBodyId < 0) return;
    const btScalar kp = 1, kd = 1, erp = 1, target_velocity = 0;
    const btScalar q = m_bodyA->getJointPosMultiDof(m_linkA)[0];
    const btScalar qd = m_bodyA->getJointVelMultiDof(m_linkA)[0];
    const btScalar position_term = erp * (target_ - q) / info.m_timeStep;
    const btScalar velocity_error = target_velocity - qd;
    const btScalar rhs = kp * position_term + qd + kd * velocity_error;
    btMultiBodySolverConstraint& row = rows.expandNonInitializing();
    row.m_solverBodyIdA = -1;
    row.m_solverBodyIdB = data.m_fixedBodyId;
    const btVector3 zero(0, 0, 0);
    fillMultiBodyConstraint(row, data, jacobianA(0), nullptr, zero, zero, zero, zero, 0, info, -m_maxAppliedImpulse,
                            m_maxAppliedImpulse, false, 1, false, rhs);
    if (stiffness_ > 0 && row.m_jacDiagABInv > 0) {
      // implicit spring: over the step tau = k (target - q - h qd') - c qd', i.e. the velocity
      // qd' = k (target - q) / (k h + c) - lambda / (h (k h + c)) for the row's impulse lambda
      const btScalar h = info.m_timeStep, kc = stiffness_ * h + damping_;
      const btScalar cfm = 1 / (h * kc);
      const btScalar diag = 1 / (1 / row.m_jacDiagABInv + cfm);
      row.m_jacDiagABInv = diag;
      row.m_rhs = (stiffness_ * (target_ - q) / kc - qd) * diag;
      row.m_cfm = cfm * diag;
    }
    row.m_orgConstraint = this;
    row.m_orgDofIndex = 0;
    const btMultibodyLink& link = m_bodyA->getLink(m_linkA);
    row.m_contactNormal1.setZero();
    row.m_relpos1CrossNormal = quatRotate(link.m_cachedWorldTransform.getRotation(), link.m_axes[0].m_topVec);
  }
  void debugDraw(btIDebugDraw*) override {}

 private:
  int island(int link) const {
    const btMultiBodyLinkCollider* c = link < 0 ? m_bodyA->getBaseCollider() : m_bodyA->getLink(link).m_collider;
    return c ? c->getIslandTag() : -1;
  }
  int parent_;
  btScalar target_ = 0, stiffness_ = 0, damping_ = 0;
};

// one Bullet world of the hold test: the hand fixed at X_WH in posture q with its soft skin,
// the object dynamic at X_WO, gravity off. the settling world and every run's world are built
// by this one function, so a run's world equals the settling world up to the restored state
struct PhysHoldWorld {
  // the solver and the motors outlive the world that uses them (members go in reverse order)
  std::unique_ptr<PhysSolver> solver;
  std::vector<std::unique_ptr<PhysMotor>> motors;
  std::unique_ptr<World> world;
  int hand = -1, obj = -1;
  double time_step = 0.0;
  bool one_sided = true;  // PhysMotor, else bullet's motors (World::set_hand_motors)

  // position targets q (rad) and torque limits (N m, > 0) for every joint of the hand; with
  // stiffness (N m/rad per joint, non-empty) every joint is a spring-damper about its target
  void drive(const Eigen::VectorXd& q, const Eigen::VectorXd& torque, const Eigen::VectorXd& stiffness = {},
             const Eigen::VectorXd& damping = {}) {
    if (!one_sided) {
      world->set_hand_motors(hand, q, torque);
      return;
    }
    if (motors.empty()) {
      for (int j = 0; j < static_cast<int>(q.size()); ++j) {
        const auto [mb, link] = world->bullet_hand_joint(hand, j);
        motors.push_back(std::make_unique<PhysMotor>(mb, link));
        world->bullet_world()->addMultiBodyConstraint(motors.back().get());
      }
    }
    for (size_t j = 0; j < motors.size(); ++j) {
      const auto i = static_cast<Eigen::Index>(j);
      motors[j]->set(q[i], torque[i] * time_step, stiffness.size() > 0 ? stiffness[i] : 0.0,
                     damping.size() > 0 ? damping[i] : 0.0);
    }
  }
  // the world first (after taking the motors out of it), then what it used
  void release() {
    if (world)
      for (auto& m : motors) world->bullet_world()->removeMultiBodyConstraint(m.get());
    world.reset();
    motors.clear();
    solver.reset();
  }
  PhysHoldWorld() = default;
  PhysHoldWorld(PhysHoldWorld&&) = default;
  PhysHoldWorld& operator=(PhysHoldWorld&&) = delete;
  ~PhysHoldWorld() { release(); }
};

PhysHoldWorld phys_hold_world(const HandModel& model, const Eigen::Isometry3d& X_WH, const Eigen::VectorXd& q,
                              const TriangleMesh& object, const Eigen::Isometry3d& X_WO,
                              const std::vector<std::vector<Eigen::Vector3d>>& pieces, const HoldOptions& options) {
  PhysHoldWorld w;
  WorldOptions wo = options.world;
  wo.gravity_W = Eigen::Vector3d::Zero();
  w.world = std::make_unique<World>(wo);
  World& world = *w.world;
  // solver effort (docs/physics.md "Speed"): stop iterating once the squared velocity
  // residual is below solver_residual, and warm-start the multibody contact rows from the
  // previous step so that a steady grasp needs few iterations
  {
    btContactSolverInfo& si = world.bullet_world()->getSolverInfo();
    si.m_leastSquaresResidualThreshold = options.solver_residual;
    si.m_linearSlop = phys_contact_slop(options);
    if (options.warm_start) si.m_solverMode |= SOLVER_USE_ARTICULATED_WARMSTARTING;
    si.m_articulatedWarmstartingFactor = options.warm_start_factor;
  }
  w.time_step = wo.time_step;
  w.one_sided = options.one_sided_motors;
  w.solver = std::make_unique<PhysSolver>(options.warm_start ? options.friction_warm_start : 0.0, options.compact_solver);
  world.bullet_world()->setMultiBodyConstraintSolver(w.solver.get());
  HandBodyOptions ho;
  ho.friction = options.hand_friction;
  ho.density = options.hand_density;
  ho.chains = options.hand_chains;
  w.hand = world.add_hand(model, X_WH, ho);
  world.set_hand_posture(w.hand, q);
  ObjectOptions oo;
  oo.dynamic = true;
  oo.mass = options.mass;
  oo.density = options.density;
  oo.friction = options.object_friction;
  oo.X_WO = X_WO;
  oo.convex_pieces_O = pieces;
  w.obj = world.add_object(object, oo);

  // soft skin (docs/physics.md "Why the squeeze failed"): compliant contacts on every hand
  // collider (bullet turns stiffness k and damping d into an implicit per-contact ERP/CFM,
  // stable for any k), and the soft-finger torques: a contact resists spinning about its normal
  // up to torsional_friction x its normal force and rolling up to rolling_friction x it. bullet
  // combines a pair's spinning (rolling) coefficients as s_A f_B + s_B f_A (btManifoldResult),
  // so the object's are 0 and the hand's are the wanted value over the object's friction
  const double f_object = options.object_friction;
  auto soften = [&](btCollisionObject* c) {
    if (c == nullptr) return;
    if (options.contact_stiffness > 0.0) c->setContactStiffnessAndDamping(options.contact_stiffness, options.contact_damping);
    c->setSpinningFriction(f_object > 0.0 ? options.torsional_friction / f_object : 0.0);
    c->setRollingFriction(f_object > 0.0 ? options.rolling_friction / f_object : 0.0);
  };
  for (btMultiBody* mb : world.bullet_hand_bodies(w.hand)) {
    soften(mb->getBaseCollider());
    for (int l = 0; l < mb->getNumLinks(); ++l) soften(mb->getLink(l).m_collider);
  }
  world.bullet_object(w.obj)->setSpinningFriction(0.0);
  world.bullet_object(w.obj)->setRollingFriction(0.0);
  world.forget_contacts();
  return w;
}

// everything one disturbance run needs; shared read-only by the runs (and their threads)
struct PhysRunContext {
  const HandModel* model = nullptr;
  const TriangleMesh* object = nullptr;
  const HoldOptions* options = nullptr;
  const std::vector<std::vector<Eigen::Vector3d>>* pieces = nullptr;
  Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();
  // the settled state every run starts from (at rest: zero velocities)
  Eigen::VectorXd q_ref;
  Eigen::Isometry3d X_ref = Eigen::Isometry3d::Identity();
  // the motors: targets with the full squeeze, torque limits
  Eigen::VectorXd target, torque, stiffness, damping;
  double mass = 0.0;
  Eigen::Matrix3d inertia_O = Eigen::Matrix3d::Zero();  // about the centre of mass, frame O
};

// the duration (s of simulated time) of a run of kind k
double phys_run_duration(const HoldOptions& o, DisturbanceKind k) {
  if (k == DisturbanceKind::kGravity) return o.gravity_time;
  if (k == DisturbanceKind::kTorque && o.torque_ramp_time > 0.0) return o.torque_ramp_time;
  return o.ramp_time;
}

// one disturbance run from the settled state in a world of its own, so that its numbers
// depend on nothing but the settled state and the run (not on the other runs, their order or
// the thread). a run under a constant load (gravity) may end early once the object is at
// rest: after rest_min_time, when its displacement plus the drift of the last rest_window
// extrapolated (x3) over the rest of the run stays below half the thresholds, it is held. a
// ramp ends at the first threshold crossing.
void phys_run(const PhysRunContext& ctx, DisturbanceResult& r) {
  const auto t0 = std::chrono::steady_clock::now();
  const bool constant_load = r.kind == DisturbanceKind::kGravity;
  // the ramps step at ramp_time_step
  HoldOptions options = *ctx.options;
  if (!constant_load) options.world.time_step = options.ramp_time_step;
  PhysHoldWorld w = phys_hold_world(*ctx.model, ctx.X_WH, ctx.q_ref, *ctx.object, ctx.X_ref, *ctx.pieces, options);
  World& world = *w.world;
  w.drive(ctx.target, ctx.torque, ctx.stiffness, ctx.damping);
  if (constant_load) world.set_gravity(options.gravity * r.direction_W);
  const double dt = options.world.time_step;
  auto steps = [&](double t) { return std::max(1, static_cast<int>(std::lround(t / dt))); };
  const double duration = phys_run_duration(options, r.kind);
  const int ns = steps(duration);
  const int rest_window = std::max(1, steps(options.rest_window));
  std::vector<Eigen::Isometry3d> history;
  if (constant_load && options.stop_at_rest) history.reserve(static_cast<size_t>(ns));
  r.held = true;
  r.fail_time = -1.0;
  // a ramp rises linearly over the run's duration to twice its predicted breakaway (so that
  // the load is resolved on the scale of the breakaway, whatever the cap), then, if still held,
  // linearly to the cap over the same duration; without a prediction below the cap, to the cap
  const int seg = ns;
  const double knee = (r.kind != DisturbanceKind::kGravity && std::isfinite(r.predicted) && r.predicted > 0.0 &&
                       2.0 * r.predicted < r.max_value)
                          ? 2.0 * r.predicted
                          : r.max_value;
  const int total = knee < r.max_value ? 2 * seg : seg;
  auto ramp = [&](int step) {
    if (step <= seg) return knee * static_cast<double>(step) / seg;
    return knee + (r.max_value - knee) * static_cast<double>(step - seg) / seg;
  };
  for (int i = 0; i < total; ++i) {
    const double v = ramp(i + 1);  // the load at the end of this step
    switch (r.kind) {
      case DisturbanceKind::kGravity: break;
      case DisturbanceKind::kForce:
        world.apply_object_wrench(w.obj, v * r.direction_W, Eigen::Vector3d::Zero());
        break;
      case DisturbanceKind::kTorque:
        world.apply_object_wrench(w.obj, Eigen::Vector3d::Zero(), v * r.direction_W);
        break;
      case DisturbanceKind::kWrench:
        world.apply_object_wrench(w.obj, v * Eigen::Vector3d(r.wrench_W.head<3>()), v * Eigen::Vector3d(r.wrench_W.tail<3>()));
        break;
    }
    world.step();
    r.run_time = (i + 1) * dt;
    const Eigen::Isometry3d X_now = world.object_pose(w.obj);
    const auto [dp, dr] = phys_motion(ctx.X_ref, X_now);
    r.translation = std::max(r.translation, dp);
    r.rotation_deg = std::max(r.rotation_deg, dr);
    if (constant_load && options.stop_at_rest && dp <= options.max_translation && dr <= options.max_rotation_deg) {
      history.push_back(X_now);
      if (r.run_time >= options.rest_min_time && static_cast<int>(history.size()) > rest_window) {
        const auto [wp, wr] = phys_motion(history[history.size() - 1 - static_cast<size_t>(rest_window)], X_now);
        const double left = (ns - i - 1) * dt, window = rest_window * dt;
        if (r.translation + 3.0 * wp / window * left < 0.5 * options.max_translation &&
            r.rotation_deg + 3.0 * wr / window * left < 0.5 * options.max_rotation_deg) {
          r.stopped_at_rest = true;
          break;
        }
      }
    }
    if (dp > options.max_translation || dr > options.max_rotation_deg) {
      r.held = false;
      r.fail_time = (i + 1) * dt;
      // the last load that was held (the load before this step)
      r.held_value = r.kind == DisturbanceKind::kGravity ? 0.0 : ramp(i);
      // minus the lag of a free body: under a ramp of rate k a free mass m needs
      // t = (6 m d / k)^(1/3) to move d, by which time the ramp reads k t (k: the ramp's rate
      // at the load held). without this a loose object would "hold" ~1 N (27 g box, 20 N in
      // 0.5 s, 5 mm)
      const double rate = (i < seg ? knee : r.max_value - knee) / duration;
      double inertia = 0.0, dist = 0.0;
      if (r.kind == DisturbanceKind::kForce) {
        inertia = ctx.mass;
        dist = options.max_translation;
      } else if (r.kind == DisturbanceKind::kTorque) {
        const Eigen::Vector3d a_O = ctx.X_ref.linear().transpose() * r.direction_W;
        inertia = a_O.dot(ctx.inertia_O * a_O);
        dist = options.max_rotation_deg * kDeg;
      }
      if (inertia > 0.0 && rate > 0.0)
        r.held_value = std::max(0.0, r.held_value - rate * std::cbrt(6.0 * inertia * dist / rate));
      break;
    }
  }
  if (r.held) r.held_value = r.max_value;
  r.wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// runs the first `count` disturbances of `runs` (each independent) on up to `threads` threads.
// a thread takes the next run not yet taken; the results do not depend on which thread ran what
void phys_run_all(const PhysRunContext& ctx, std::vector<DisturbanceResult>& runs, size_t count, int threads) {
  const int n = static_cast<int>(std::min(count, runs.size()));
  threads = std::clamp(threads, 1, std::max(1, n));
  std::atomic<int> next{0};
  std::vector<std::exception_ptr> errors(static_cast<size_t>(threads));
  auto work = [&](int t) {
    try {
      for (int i = next++; i < n; i = next++) phys_run(ctx, runs[static_cast<size_t>(i)]);
    } catch (const std::exception&) {
      errors[static_cast<size_t>(t)] = std::current_exception();
      next = n;  // the others stop after their current run
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work, t);
  work(0);
  for (std::thread& th : pool) th.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
}

// the jacobian (hand frame, 3 x joints) of the contact point on its link (st at the hand's
// posture): column j is the point's velocity per unit turn of joint j, 0 for a joint that does
// not move the link
Eigen::Matrix3Xd phys_contact_jacobian(const HandModel& model, const KinematicState& st, const Eigen::Isometry3d& X_HW,
                                       const WorldContact& c) {
  return point_jacobian_B(model.tree, st, c.link, X_HW * c.p_W);
}

// the contact's speed into the object (m/rad) when joint j turns: n . J_c column j
double phys_contact_speed(const HandModel& model, const KinematicState& st, const Eigen::Isometry3d& X_HW,
                          const WorldContact& c, int j) {
  return (X_HW.linear() * c.n_W.normalized()).dot(phys_contact_jacobian(model, st, X_HW, c).col(j));
}

// palm links: the palm frame and the links that carry only palm prisms (the ring and little
// carpometacarpal links); the arm holds them, the fingers press
bool phys_pressed(const HandModel& model, const WorldContact& c) {
  if (c.link < 0) return false;
  bool prism = false;
  for (const HandConvex& v : model.convexes) prism = prism || v.link == c.link;
  if (!prism) return true;
  for (const HandCapsule& v : model.capsules)
    if (v.link == c.link) return true;
  return false;
}

// the joint advance (rad, per joint) that moves each pressed contact `depth` + its gap further
// into the object: per finger the least-squares dq with n_c . J_c dq = depth - penetration_c
Eigen::VectorXd phys_touch_advance(const HandModel& model, const Eigen::Isometry3d& X_WH, const Eigen::VectorXd& q,
                                   const std::vector<WorldContact>& contacts, double depth) {
  const int n = model.num_joints();
  KinematicState st;
  forward_kinematics(model.tree, q, &st);
  const Eigen::Isometry3d X_HW = X_WH.inverse();
  Eigen::VectorXd advance = Eigen::VectorXd::Zero(n);
  for (int f = 0; f < kNumFingers; ++f) {
    std::vector<const WorldContact*> rows;
    for (const WorldContact& c : contacts)
      if (phys_pressed(model, c) && static_cast<int>(model.joint_finger[c.link]) == f) rows.push_back(&c);
    if (rows.empty()) continue;
    std::vector<int> cols;
    for (int j = 0; j < n; ++j)
      if (static_cast<int>(model.joint_finger[j]) == f) cols.push_back(j);
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(cols.size()));
    Eigen::VectorXd b(static_cast<Eigen::Index>(rows.size()));
    for (size_t r = 0; r < rows.size(); ++r) {
      const auto ri = static_cast<Eigen::Index>(r);
      b[ri] = std::max(0.0, depth - rows[r]->penetration);
      for (size_t k = 0; k < cols.size(); ++k)
        if (joint_moves_link(model.tree, cols[k], rows[r]->link))
          A(ri, static_cast<Eigen::Index>(k)) = phys_contact_speed(model, st, X_HW, *rows[r], cols[k]);
    }
    const Eigen::VectorXd dq = A.completeOrthogonalDecomposition().solve(b);
    for (size_t k = 0; k < cols.size(); ++k) advance[cols[k]] += dq[static_cast<Eigen::Index>(k)];
  }
  return advance;
}

// the position preload's targets: each touching finger advances its flexion joints (in the
// closing coupling ratios) until its deepest contact would sit squeeze force / contact_stiffness
// further into the object, so that the skin pushes with about that force; no joint advances
// more than preload_deg
Eigen::VectorXd phys_preload_targets(const HandModel& model, const Eigen::Isometry3d& X_WH, const Eigen::VectorXd& q,
                                     const std::vector<WorldContact>& contacts,
                                     const std::array<double, kNumFingers>& finger_force, const HoldOptions& o) {
  KinematicState st;
  forward_kinematics(model.tree, q, &st);
  const Eigen::Isometry3d X_HW = X_WH.inverse();
  Eigen::VectorXd target = q;
  const auto chains = phys_chains(model, ClosingCoupling{});
  for (int f = 0; f < kNumFingers; ++f) {
    const double force = o.contact_stiffness > 0.0 ? finger_force[static_cast<size_t>(f)] / o.contact_stiffness : 0.0;
    if (!(force > 0.0)) continue;
    // the skin acts from contact_slop deep in bullet's geometry (the exact surface + the
    // margin), and a contact whose exact gap is larger than the margin has that much to go
    // first (its smallest gap: the contacts' penetration is minus their exact gap)
    double gap_min = std::numeric_limits<double>::infinity();
    for (const WorldContact& c : contacts)
      if (c.link >= 0 && static_cast<int>(model.joint_finger[c.link]) == f) gap_min = std::min(gap_min, -c.penetration);
    const double to_go = std::isfinite(gap_min) ? std::max(0.0, gap_min - kWorldHullMargin) : 0.0;
    const double depth = force + std::max(0.0, phys_contact_slop(o) - kWorldHullMargin) + to_go;
    const FingerChain& ch = chains[static_cast<size_t>(f)];
    double v_max = 0.0;  // largest speed (m per unit of the closing parameter) of a contact into the object
    for (const WorldContact& c : contacts) {
      if (c.link < 0 || static_cast<int>(model.joint_finger[c.link]) != f) continue;
      double v = 0.0;
      for (size_t k = 0; k < ch.joints.size(); ++k)
        if (joint_moves_link(model.tree, ch.joints[k], c.link)) v += ch.ratio[k] * phys_contact_speed(model, st, X_HW, c, ch.joints[k]);
      v_max = std::max(v_max, v);
    }
    if (v_max < 1e-6) continue;  // no contact that the finger's flexion pushes into the object
    double ds = depth / v_max;
    double r_max = 0.0;
    for (double r : ch.ratio) r_max = std::max(r_max, r);
    if (r_max > 0.0) ds = std::min(ds, o.preload_deg * kDeg / r_max);  // cap per joint
    for (size_t k = 0; k < ch.joints.size(); ++k) {
      const KinematicJoint& kj = model.tree.joints[ch.joints[k]];
      target[ch.joints[k]] = std::clamp(q[ch.joints[k]] + ch.ratio[k] * ds, kj.lower, kj.upper);
    }
  }
  return target;
}

// the muscle squeeze at posture q with contacts cs: the largest internal squeeze
// (contact_forces.h: no net force or torque on the object, in the friction cones) in which no
// finger contact pushes more than its finger's force shared by the finger's contacts, while the
// palm's contacts push back whatever balances the fingers; tau = sum_c J_c^T f_c, the joint
// torques that press those forces
struct PhysSqueeze {
  Eigen::VectorXd tau;
  double normal_force = 0.0;  // N, the finger contacts' normal forces summed
  std::array<double, kNumFingers> finger_force{};  // N, the same per finger
  std::string status;         // the program's status, empty when nothing was pressed
};
PhysSqueeze phys_squeeze(const HandModel& model, const Eigen::Isometry3d& X_WH, const Eigen::VectorXd& q,
                         const std::vector<WorldContact>& cs, const Eigen::Vector3d& com_W, const HoldOptions& o) {
  const int n = model.num_joints();
  PhysSqueeze out;
  out.tau = Eigen::VectorXd::Zero(n);
  std::array<int, kNumFingers> count{};
  for (const WorldContact& c : cs)
    if (phys_pressed(model, c)) ++count[static_cast<size_t>(model.joint_finger[c.link])];
  std::vector<double> bound;
  bool any = false;
  for (const WorldContact& c : cs) {
    const int f = phys_pressed(model, c) ? static_cast<int>(model.joint_finger[c.link]) : -1;
    const double b = f < 0 ? std::numeric_limits<double>::infinity() : phys_finger_force(o, f) / count[static_cast<size_t>(f)];
    any = any || (f >= 0 && b > 0.0);
    bound.push_back(b);
  }
  if (!any) return out;
  ContactForceOptions fo;
  fo.mu = o.hand_friction * o.object_friction;
  fo.torsional = o.torsional_friction;
  fo.com = com_W;
  const ContactForceResult sq = internal_squeeze(quality_contacts(cs), bound, fo);
  out.status = to_string(sq.status);
  if (sq.status != ContactForceStatus::kOk) return out;
  KinematicState st;
  forward_kinematics(model.tree, q, &st);
  const Eigen::Isometry3d X_HW = X_WH.inverse();
  for (size_t i = 0; i < cs.size(); ++i) {
    if (!phys_pressed(model, cs[i])) continue;
    out.normal_force += sq.fn[i];
    out.finger_force[static_cast<size_t>(model.joint_finger[cs[i].link])] += sq.fn[i];
    const Eigen::Vector3d f_H = X_HW.linear() * sq.f[i];
    const Eigen::Matrix3Xd J = phys_contact_jacobian(model, st, X_HW, cs[i]);
    for (int j = 0; j < n; ++j)
      if (joint_moves_link(model.tree, j, cs[i].link)) out.tau[j] += f_H.dot(J.col(j));
  }
  return out;
}

// the radius of the capsule named `name` of the model (0 when there is none)
double capsule_radius(const HandModel& model, const std::string& name) {
  for (const HandCapsule& c : model.capsules)
    if (c.name == name) return c.radius;
  return 0.0;
}

}  // namespace

std::vector<WorldContact> exact_contacts(const HandModel& model, const Eigen::Isometry3d& X_WH,
                                              const Eigen::VectorXd& q, const TriangleMesh& object,
                                              const Eigen::Isometry3d& X_WO, double max_gap) {
  const std::shared_ptr<const MeshDistance> dist = shared_mesh_distance(object);
  KinematicState st;
  forward_kinematics(model.tree, q, &st);
  const Eigen::Isometry3d X_OH = X_WO.inverse() * X_WH;
  std::vector<WorldContact> out;
  for (const ColliderClearance& c : hand_clearances(model, st, *dist, X_OH)) {
    if (!(c.gap <= max_gap)) continue;
    const MeshDistanceResult r = dist->closest_point(c.p_O);
    WorldContact w;
    w.p_W = X_WO * r.closest;
    // the contact normal: from the collider's nearest point (a capsule's axis point, a prism's
    // surface point) to the surface point, where that point is outside the object; the mesh's
    // normal there is a face's, or at an edge or a vertex the average of its faces', which
    // tilts a fingertip beside a lid's rim edge by 45 deg
    const bool outside = c.capsule ? c.gap > -capsule_radius(model, c.name) : c.gap > 0.0;
    const Eigen::Vector3d d_O = r.closest - c.p_O;
    const Eigen::Vector3d n_O = outside && d_O.norm() > 1e-7 ? Eigen::Vector3d(d_O.normalized()) : Eigen::Vector3d(-r.normal);
    w.n_W = X_WO.linear() * n_O;
    w.penetration = -c.gap;
    w.link = c.link;
    w.link_name = c.link < 0 ? "palm"
                             : model.tree.joints[static_cast<size_t>(c.link)].name + " " +
                                   model.labels[static_cast<size_t>(c.link)];
    out.push_back(w);
  }
  return out;
}

HoldResult hold_test(const HandModel& model, const Eigen::Isometry3d& X_WH, const Eigen::VectorXd& q_given,
                     const TriangleMesh& object, const Eigen::Isometry3d& X_WO,
                     const std::vector<WorldContact>& contacts_given, const HoldOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  phys_check_options(options);
  const int n = model.num_joints();
  if (q_given.size() != n)
    throw InputError("hold_test: closed posture has " + std::to_string(q_given.size()) + " angles, the hand has " +
                     std::to_string(n));
  HoldResult res;
  // the grip comes from the squeeze, not from an overlap: a posture whose colliders overlap the
  // object deeper than max_start_overlap first has its fingers opened out of it (close_hand
  // with no finger closing), and its contacts are then the exact ones there
  Eigen::VectorXd q_closed = q_given;
  bool opened = false;
  if (options.max_start_overlap >= 0.0) {
    // bullet's skin acts where a collider meets the object's hull, kWorldHullMargin outside
    // its surface: a finger closer than that (less max_start_overlap) presses before any
    // squeeze. Each such finger opens in its closing ratios, 0.25 deg of its closing parameter
    // at a time, until its colliders clear the hull (exact gaps); the squeeze then presses its
    // force from there (phys_preload_targets counts the gap)
    const std::shared_ptr<const MeshDistance> dist = shared_mesh_distance(object);
    const Eigen::Isometry3d X_OH = X_WO.inverse() * X_WH;
    const auto chains = finger_flexion_chains(model);
    HandClearanceOptions hco;
    hco.convexes = false;  // the fingers' capsules (the palm prisms do not move)
    auto finger_gap = [&](const Eigen::VectorXd& q, int f) {
      KinematicState st;
      forward_kinematics(model.tree, q, &st);
      HandClearanceOptions one = hco;
      one.finger = f;
      double g = std::numeric_limits<double>::infinity();
      for (const ColliderClearance& c : hand_clearances(model, st, *dist, X_OH, one)) g = std::min(g, c.gap);
      return g;
    };
    // every finger's smallest gap at the closed posture, in one pass
    std::array<double, kNumFingers> gap0;
    gap0.fill(std::numeric_limits<double>::infinity());
    {
      KinematicState st;
      forward_kinematics(model.tree, q_closed, &st);
      for (const ColliderClearance& c : hand_clearances(model, st, *dist, X_OH, hco))
        if (c.finger >= 0) gap0[static_cast<size_t>(c.finger)] = std::min(gap0[static_cast<size_t>(c.finger)], c.gap);
    }
    const double clear = kWorldHullMargin - options.max_start_overlap;
    double deepest = 0.0;
    for (int f = 0; f < kNumFingers; ++f) {
      const double g0 = gap0[static_cast<size_t>(f)];
      if (!(g0 < clear)) continue;
      deepest = std::max(deepest, kWorldHullMargin - g0);
      for (int it = 0; it < 240 && finger_gap(q_closed, f) < kWorldHullMargin; ++it) {
        if (!flex_finger(model, chains[static_cast<size_t>(f)], -0.25 * kDeg, &q_closed)) break;
      }
      opened = true;
    }
    if (opened) {
      res.warnings.push_back("the start posture pressed into bullet's skin by up to " + format_number(deepest * 1000) +
                             " mm: those fingers were opened to clear it, so that the squeeze alone presses");
    }
  }
  res.q_closed = q_closed;
  // the squeeze presses the touching links: the given contacts, else those of the exact
  // geometry at the closed posture (touching: clearance within 1 mm)
  const std::vector<WorldContact> contacts_closed = contacts_given.empty() || opened
                                                        ? exact_contacts(model, X_WH, q_closed, object, X_WO, 0.001)
                                                        : contacts_given;
  const MeshProperties mp = *shared_mesh_properties(object);
  if (!mp.closed && options.mass <= 0.0)
    throw InputError("object mesh '" + object.name + "' is open (" + std::to_string(mp.boundary_edges) +
                     " boundary edges): its volume, mass and inertia are undefined; the hold test needs an "
                     "explicit mass for it (option mass, kg)");

  // the settling world: gravity off, the hand fixed at the wrist, the object dynamic
  std::vector<std::vector<Eigen::Vector3d>> pieces;
  if (options.decompose) pieces = object_convex_pieces(object, options.pieces);
  res.convex_pieces = std::max<int>(1, static_cast<int>(pieces.size()));
  PhysHoldWorld hw = phys_hold_world(model, X_WH, q_closed, object, X_WO, pieces, options);
  World& world = *hw.world;
  const int hand = hw.hand, obj = hw.obj;
  res.mass = world.object_mass(obj);
  if (mp.closed) {
    res.mass_properties = mass_properties(object, options.density);
    if (options.mass > 0.0) res.mass_properties = scale_to_mass(res.mass_properties, options.mass);
  } else {
    res.warnings.push_back("open mesh: mass " + std::to_string(options.mass) +
                           " kg given, inertia from the collider's bounding box");
  }
  // bullet's default combination of the two friction coefficients is their product
  res.friction = options.hand_friction * options.object_friction;

  // the motors (docs/physics.md "The grip"). every joint has a position motor whose torque
  // limit is hold_force x the distance from the joint to its fingertip (at least
  // min_joint_torque, and twice the squeeze's torque). the muscle grip (finger_stiffness > 0):
  // the motors are springs; the fingers first advance onto the object, then press the squeeze
  // that their contacts can balance. the position preload (finger_stiffness = 0): stiff motors
  // whose targets lie beyond the contact by the skin's compression at the squeeze force
  KinematicState st;
  forward_kinematics(model.tree, q_closed, &st);
  Eigen::VectorXd target = q_closed, torque(n), stiffness, damping;  // stiffness empty: stiff motors
  // m, per joint: the distance from the joint to its finger's fingertip
  Eigen::VectorXd lever(n);
  for (int j = 0; j < n; ++j) {
    const HandFingertip& tip = model.fingertips[static_cast<int>(model.joint_finger[j])];
    lever[j] = (point_position(st, tip.link, tip.p_L) - st.X_BJ[j].translation()).norm();
    torque[j] = std::max(options.min_joint_torque, options.hold_force * lever[j]);
  }
  const bool muscle = options.finger_stiffness > 0.0;
  if (muscle) {
    // every joint a spring of stiffness k_tip x lever^2 (lever: joint to fingertip, so that a
    // fingertip pushed along its flexion feels about k_tip), k_tip = finger_stiffness +
    // finger_stiffening x the finger's squeeze force: a finger that presses harder is stiffer
    stiffness.resize(n);
    damping.resize(n);
    for (int j = 0; j < n; ++j) {
      const double arm = std::max(0.005, lever[j]);
      const double k_tip = options.finger_stiffness + options.finger_stiffening *
                                                          phys_finger_force(options, static_cast<int>(model.joint_finger[j]));
      stiffness[j] = k_tip * arm * arm;
      damping[j] = options.finger_damping_time * stiffness[j];
    }
    // phase 1 target: the touching fingers advance until their contacts reach the depth at
    // which bullet's skin acts (contact_slop in bullet's geometry: the exact surface plus the
    // hull margin): the least-squares joint advance dq with n_c . J_c dq = depth to go
    target = q_closed + phys_touch_advance(model, X_WH, q_closed, contacts_closed,
                                           phys_contact_slop(options) - kWorldHullMargin);
  } else {
    // each finger's preload: its force of the largest balanced squeeze of the closed contacts
    // (balanced_squeeze), or its squeeze force as given
    std::array<double, kNumFingers> force{};
    for (int f = 0; f < kNumFingers; ++f) force[static_cast<size_t>(f)] = phys_finger_force(options, f);
    if (options.balanced_squeeze) {
      const Eigen::Vector3d com_W = world.object_pose(obj) * world.object_body_frame(obj).translation();
      const PhysSqueeze sq = phys_squeeze(model, X_WH, q_closed, contacts_closed, com_W, options);
      res.squeeze_force = sq.normal_force;
      res.squeeze_status = sq.status;
      // (no balanced squeeze at the closed contacts, their normals unable to cancel: nothing
      // is pressed. Pressing the squeeze forces as given there made no more grasps hold on
      // bench/validity.lua and put the physics where the prediction cannot follow: the
      // agreement study's force rho 0.74 against 0.80 over its first 150 grasps, 2026-12-22)
      force = sq.finger_force;
    }
    target = phys_preload_targets(model, X_WH, q_closed, contacts_closed, force, options);
    // a motor presses its finger's preload with room to spare (twice it at the fingertip)
    for (int j = 0; j < n; ++j)
      torque[j] = std::max(torque[j], 2.0 * force[static_cast<size_t>(model.joint_finger[j])] * lever[j]);
  }
  // settle: the targets ramped in over the first 60% of the settling time so that the fingers
  // press gently. with the muscle grip the first 30% bring the fingers onto the object, then
  // the squeeze of the contacts bullet has there is computed and ramped in over the next 30%
  Eigen::VectorXd from = q_closed;
  auto drive = [&](double frac) {
    hw.drive(Eigen::VectorXd(from + frac * (target - from)), torque, stiffness, damping);
  };
  drive(0.0);
  const double dt = options.world.time_step;
  auto steps = [&](double t) { return std::max(1, static_cast<int>(std::lround(t / dt))); };
  const int settle_steps = options.settle_time > 0.0 ? steps(options.settle_time) : 0;
  double worst_t = 0.0, worst_r = 0.0;
  const int ramp_steps = std::max(1, static_cast<int>((muscle ? 0.3 : 0.6) * settle_steps));
  // the speed at the end is the mean over the last rest_window (the motion across it over its
  // length): the speed of one step also counts a jitter in place (a wrap's skin springs
  // vibrate the object by fractions of a millimetre), which the runs start without anyway
  const int window = std::clamp(steps(options.rest_window), 1, std::max(1, settle_steps));
  std::vector<Eigen::Isometry3d> poses{world.object_pose(obj)};
  poses.reserve(static_cast<size_t>(settle_steps) + 1);
  int phase_start = 0;
  for (int i = 0; i < settle_steps; ++i) {
    if (muscle && i == ramp_steps) {
      // phase 2: the squeeze at the contacts the fingers have now
      const Eigen::VectorXd q_now = world.hand_posture(hand);
      const std::vector<WorldContact> now = world_contacts(world, hand, obj);
      const Eigen::Vector3d com_W = world.object_pose(obj) * world.object_body_frame(obj).translation();
      const PhysSqueeze sq = phys_squeeze(model, X_WH, q_now, now, com_W, options);
      res.squeeze_force = sq.normal_force;
      res.squeeze_status = sq.status;
      from = target;
      for (int j = 0; j < n; ++j) {
        target[j] = from[j] + sq.tau[j] / stiffness[j];
        torque[j] = std::max(torque[j], 2.0 * std::abs(sq.tau[j]));
      }
      phase_start = i;
    }
    drive(std::min(1.0, static_cast<double>(i + 1 - phase_start) / ramp_steps));
    world.step();
    poses.push_back(world.object_pose(obj));
    const auto [dp, dr] = phys_motion(X_WO, poses.back());
    worst_t = std::max(worst_t, dp);
    worst_r = std::max(worst_r, dr);
  }
  if (settle_steps > 0) {
    const auto [vp, vr] = phys_motion(poses[poses.size() - 1 - static_cast<size_t>(window)], poses.back());
    res.settle_speed = vp / (window * dt);
    res.settle_angular_speed_deg = vr / (window * dt);
  }
  res.settle_translation = worst_t;
  res.settle_rotation_deg = worst_r;
  // the squeeze may shift the object into its equilibrium; it must come to rest there
  res.settled = worst_t <= options.settle_max_translation && worst_r <= options.settle_max_rotation_deg &&
                res.settle_speed <= options.settle_max_speed &&
                res.settle_angular_speed_deg <= options.settle_max_angular_speed_deg;
  // the settled state every run starts from
  PhysRunContext ctx;
  ctx.model = &model;
  ctx.object = &object;
  ctx.options = &options;
  ctx.pieces = &pieces;
  ctx.X_WH = X_WH;
  ctx.q_ref = model.clamp(world.hand_posture(hand));
  ctx.X_ref = world.object_pose(obj);
  res.q_settled = ctx.q_ref;
  res.X_WO_settled = ctx.X_ref;
  ctx.target = target;
  ctx.torque = torque;
  ctx.stiffness = stiffness;
  ctx.damping = damping;
  ctx.mass = res.mass;
  ctx.inertia_O = res.mass_properties.inertia_O;
  // the contacts and their normal forces in the state the runs start from: a world restored
  // from the settled state as a run's is, after rest_window at rest (bullet's soft contacts
  // press per manifold point, and a fresh world's manifolds hold fewer points than the
  // settling world's: on a two-pad pinch the settling world's grip read 6.2 N, the runs' 4.3 N).
  // needed now for the quality when no closed contacts are given, else gathered while the runs
  // go on
  auto gather_contacts = [&] {
    PhysHoldWorld pw = phys_hold_world(model, X_WH, ctx.q_ref, object, ctx.X_ref, pieces, options);
    pw.drive(ctx.target, ctx.torque, ctx.stiffness, ctx.damping);
    for (int i = 0; i < window; ++i) pw.world->step();
    res.contacts = world_contacts(*pw.world, pw.hand, pw.obj);
    for (const WorldContact& c : res.contacts) res.grip_force += c.normal_force;
    pw.release();
  };
  if (contacts_closed.empty()) gather_contacts();
  res.settle_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();

  // the quality's weakest direction (disturbance along -u: the grasp applies least along u)
  const Eigen::Vector3d com_W = ctx.X_ref * world.object_body_frame(obj).translation();
  // the object's reach L: its largest distance from the centre of mass to a vertex (m)
  double reach = 0.0;
  for (const auto& v : object.vertices) reach = std::max(reach, (ctx.X_ref * v - com_W).norm());
  const std::vector<WorldContact>& qc = contacts_closed.empty() ? res.contacts : contacts_closed;
  if (options.weakest_direction && !qc.empty()) {
    QualityOptions qo = options.quality;
    qo.mu = res.friction;
    qo.torsional = options.torsional_friction;  // the same soft-finger contact as the skin's
    qo.com = com_W;
    if (!qo.torque_scale) qo.torque_scale = std::max(reach, 1e-3);
    res.quality = grasp_quality(quality_contacts(qc), qo);
  }

  // the ramps' caps (HoldOptions::max_force, max_torque; 0: 50 m g, 50 m g L)
  const double max_force = options.max_force > 0.0 ? options.max_force : 50.0 * res.mass * options.gravity;
  const double max_torque = options.max_torque > 0.0 ? options.max_torque : 50.0 * res.mass * options.gravity * reach;
  // the runs, in the order of the results
  const char* axes[3] = {"x", "y", "z"};
  std::vector<DisturbanceResult> runs;
  size_t runs_to_do = 0;
  if (options.gravity_tests) {
    for (int a = 0; a < 3; ++a) {
      for (int sgn : {-1, 1}) {
        DisturbanceResult r;
        r.kind = DisturbanceKind::kGravity;
        r.direction_W = Eigen::Vector3d::Unit(a) * sgn;
        r.name = std::string("gravity ") + (sgn < 0 ? "-" : "+") + axes[a];
        r.max_value = res.mass * options.gravity;
        runs.push_back(r);
      }
    }
  }
  for (int kind = 0; kind < 2; ++kind) {
    const bool force = kind == 0;
    if (force ? !options.force_ramps : !options.torque_ramps) continue;
    for (int a = 0; a < 3; ++a) {
      for (int sgn : {1, -1}) {
        DisturbanceResult r;
        r.kind = force ? DisturbanceKind::kForce : DisturbanceKind::kTorque;
        r.direction_W = Eigen::Vector3d::Unit(a) * sgn;
        r.name = std::string(force ? "force " : "torque ") + (sgn < 0 ? "-" : "+") + axes[a];
        r.max_value = force ? max_force : max_torque;
        runs.push_back(r);
      }
    }
  }
  if (options.weakest_direction && res.quality && res.quality->weakest_direction.size() == 6) {
    DisturbanceResult r;
    r.kind = DisturbanceKind::kWrench;
    r.name = "weakest";
    const Eigen::VectorXd& u = res.quality->weakest_direction;
    // wrench-space torques are torque / L: a unit step along -u is (f, L tau) physically
    r.wrench_W.head<3>() = -u.head<3>();
    r.wrench_W.tail<3>() = -res.quality->torque_scale * u.tail<3>();
    r.direction_W = r.wrench_W.head<3>();
    r.max_value = max_force;
    runs.push_back(r);
  } else if (options.weakest_direction) {
    res.warnings.push_back(res.quality ? "weakest direction unavailable: quality " +
                                             std::string(to_string(res.quality->status)) + " " + res.quality->message
                                       : "weakest direction unavailable: no contacts");
  }
  if (options.force_ramps && options.diagonal_ramps) {
    for (int sx : {1, -1})
      for (int sy : {1, -1})
        for (int sz : {1, -1}) {
          DisturbanceResult r;
          r.kind = DisturbanceKind::kForce;
          r.direction_W = Eigen::Vector3d(sx, sy, sz).normalized();
          r.name = std::string("force ") + (sx > 0 ? "+x" : "-x") + (sy > 0 ? "+y" : "-y") + (sz > 0 ? "+z" : "-z");
          r.max_value = max_force;
          runs.push_back(r);
        }
  }
  runs_to_do = runs.size();
  if (!res.settled) {
    // nothing to disturb: the grasp did not even settle
    for (DisturbanceResult& r : runs) {
      r.held = false;
      r.fail_time = 0.0;
    }
    runs_to_do = 0;
  }
  // the contacts after settling, then the analytic breakaway of every run (the ramps rise on
  // its scale, phys_run)
  if (!contacts_closed.empty()) gather_contacts();
  // the analytic breakaway: the settled contacts, each within its settled normal
  // force, balancing the run's load (contact_forces.h; the same friction and soft-finger pair)
  if (res.settled && !res.contacts.empty()) {
    std::vector<double> bound;
    for (const WorldContact& c : res.contacts) bound.push_back(std::max(0.0, c.normal_force));
    ContactForceOptions fo;
    fo.mu = res.friction;
    fo.torsional = options.torsional_friction;
    fo.com = com_W;
    const std::vector<Contact> qc_settled = quality_contacts(res.contacts);
    for (DisturbanceResult& r : runs) {
      Eigen::Matrix<double, 6, 1> w = Eigen::Matrix<double, 6, 1>::Zero();
      if (r.kind == DisturbanceKind::kTorque)
        w.tail<3>() = r.direction_W;
      else if (r.kind == DisturbanceKind::kWrench)
        w = r.wrench_W;
      else
        w.head<3>() = r.direction_W;
      if (!(w.norm() > 0.0)) continue;
      const ContactForceResult b = breakaway_load(qc_settled, bound, w, fo);
      if (b.status == ContactForceStatus::kOk || b.status == ContactForceStatus::kUnbounded) r.predicted = b.value;
      if (res.quality && res.quality->status == QualityStatus::kOk) {
        double total = 0.0;
        for (double f : bound) total += f;
        r.predicted_l1 = res.quality->epsilon * total * (r.kind == DisturbanceKind::kTorque ? res.quality->torque_scale : 1.0);
      }
    }
  }
  phys_run_all(ctx, runs, runs_to_do, options.threads);
  hw.release();  // the settling world is no longer needed

  for (DisturbanceResult& r : runs) r.capped = r.kind != DisturbanceKind::kGravity && r.held;

  // overall
  res.min_ramp_fraction = 1.0;
  bool any_ramp = false;
  double min_force = 1e300, min_torque = 1e300;
  for (const DisturbanceResult& r : runs) {
    if (r.kind == DisturbanceKind::kGravity && r.held) ++res.gravity_held;
    if (r.kind == DisturbanceKind::kForce) min_force = std::min(min_force, r.held_value);
    if (r.kind == DisturbanceKind::kTorque) min_torque = std::min(min_torque, r.held_value);
    if (r.kind == DisturbanceKind::kForce || r.kind == DisturbanceKind::kTorque) {
      res.min_ramp_fraction = std::min(res.min_ramp_fraction, r.held_value / r.max_value);
      any_ramp = true;
    }
    if (r.kind == DisturbanceKind::kWrench) res.weakest_held = r.held_value;
  }
  if (options.gravity_tests) res.holds_gravity_all = res.gravity_held == 6;
  if (options.force_ramps) res.min_force_held = min_force;
  if (options.torque_ramps) res.min_torque_held = min_torque;
  if (!any_ramp) res.min_ramp_fraction = 0.0;
  res.results = std::move(runs);
  res.wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

GraspCheck check_grasp(const HandModel& model, const Eigen::Isometry3d& X_WH, const Eigen::VectorXd& q_start,
                       const TriangleMesh& object, const Eigen::Isometry3d& X_WO, const CloseOptions& close_options,
                       const HoldOptions& hold_options) {
  GraspCheck out;
  World world(hold_options.world);
  const int hand = world.add_hand(model, X_WH);
  ObjectOptions oo;
  oo.X_WO = X_WO;
  const int obj = world.add_object(object, oo);
  out.closed = close_hand(world, hand, obj, q_start, close_options);
  out.hold = hold_test(model, X_WH, out.closed.q, object, X_WO, out.closed.contacts, hold_options);
  return out;
}

}  // namespace gs
