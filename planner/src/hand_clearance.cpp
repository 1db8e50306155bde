// The signed gap of every hand collider to an object mesh; see hand_clearance.h.
#include <graspsim/planner/hand_clearance.h>

#include <graspsim/planner/error.h>
#include <graspsim/planner/format.h>

#include <algorithm>
#include <cmath>

namespace gs {

namespace {

using Eigen::Vector3d;

// signed distance of p_O (negative inside): the winding number decides the side of a closed
// mesh, the closest feature's pseudo-normal that of an open one. Points provably farther than
// `far` are returned as +far (their exact distance is not needed)
double signed_distance(const MeshDistance& object, const Vector3d& p_O, double far) {
  if (object.distance_exceeds(p_O, far)) {
    if (!object.closed() || !object.inside(p_O)) return far;
  }
  const MeshDistanceResult r = object.closest_point(p_O);
  if (!object.closed()) return r.signed_distance;
  return object.inside(p_O) ? -r.distance : r.distance;
}

// the smallest signed distance along the segment a-b (O) and where: every step, then a
// golden-section search on the two intervals around the smallest sample
double segment_min(const MeshDistance& object, const Vector3d& a, const Vector3d& b, double step, double far,
                   Vector3d* at) {
  const double len = (b - a).norm();
  const int n = std::max(2, static_cast<int>(std::ceil(len / step)) + 1);
  auto point = [&](double t) -> Vector3d { return a + (b - a) * t; };
  int best = 0;
  double best_d = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i) {
    const double d = signed_distance(object, point(static_cast<double>(i) / (n - 1)), far);
    if (d < best_d) {
      best_d = d;
      best = i;
    }
  }
  double best_t = static_cast<double>(best) / (n - 1);
  if (best_d < far) {
    const double h = 1.0 / (n - 1);
    double lo = std::max(0.0, best_t - h), hi = std::min(1.0, best_t + h);
    constexpr double kPhi = 0.6180339887498949;
    double x1 = hi - kPhi * (hi - lo), x2 = lo + kPhi * (hi - lo);
    double f1 = signed_distance(object, point(x1), far), f2 = signed_distance(object, point(x2), far);
    for (int it = 0; it < 20 && (hi - lo) * len > 1e-5; ++it) {
      if (f1 < f2) {
        hi = x2;
        x2 = x1;
        f2 = f1;
        x1 = hi - kPhi * (hi - lo);
        f1 = signed_distance(object, point(x1), far);
      } else {
        lo = x1;
        x1 = x2;
        f1 = f2;
        x2 = lo + kPhi * (hi - lo);
        f2 = signed_distance(object, point(x2), far);
      }
    }
    const double t = f1 < f2 ? x1 : x2;
    const double d = std::min(f1, f2);
    if (d < best_d) {
      best_d = d;
      best_t = t;
    }
  }
  *at = point(best_t);
  return best_d;
}

// a convex prism's gap: its surface grid's smallest signed distance, and the deepest point of
// the mesh inside it (distance to its nearest face plane)
double convex_gap(const MeshDistance& object, const std::vector<Vector3d>& vertices_O,
                  const std::vector<Eigen::Vector3i>& triangles_O, const std::vector<Vector3d>& pts,
                  const std::vector<Eigen::Vector3i>& tris, double step, double far, Vector3d* at) {
  double best = std::numeric_limits<double>::infinity();
  auto test = [&](const Vector3d& p) {
    const double d = signed_distance(object, p, far);
    if (d < best) {
      best = d;
      *at = p;
    }
  };
  for (const Vector3d& p : pts) test(p);
  // face planes (outward), for the clipping below
  std::vector<std::pair<Vector3d, double>> planes;
  // the dorsal face (the second outline, hand_model.h) is gridded only at its corners: an
  // object reaches it only through the palmar face or the sides
  const int half = static_cast<int>(pts.size() / 2);
  for (const Eigen::Vector3i& t : tris) {
    const Vector3d &a = pts[static_cast<size_t>(t[0])], &b = pts[static_cast<size_t>(t[1])],
                   &c = pts[static_cast<size_t>(t[2])];
    const Vector3d e1 = b - a, e2 = c - a;
    const bool dorsal = t[0] >= half && t[1] >= half && t[2] >= half;
    const int n1 = std::max(1, static_cast<int>(std::ceil(e1.norm() / step)));
    const int n2 = std::max(1, static_cast<int>(std::ceil(e2.norm() / step)));
    for (int i = 0; i <= n1 && !dorsal; ++i) {
      for (int j = 0; j <= n2; ++j) {
        const double u = static_cast<double>(i) / n1, v = static_cast<double>(j) / n2;
        if (u + v > 1.0 + 1e-12) continue;
        test(a + u * e1 + v * e2);
      }
    }
    const Vector3d nrm = e1.cross(e2);
    if (nrm.norm() > 1e-15) planes.emplace_back(nrm.normalized(), nrm.normalized().dot(a));
  }
  // the mesh's triangles clipped to the prism (Sutherland-Hodgman against every face plane):
  // the corners of the clipped polygons lie inside it, and the deepest of them gives the depth
  Eigen::AlignedBox3d box;
  for (const Vector3d& p : pts) box.extend(p);
  std::vector<Vector3d> poly, next;
  std::vector<int> near;
  object.triangles_in_box(box.min(), box.max(), &near);
  for (int ti : near) {
    const Eigen::Vector3i& t = triangles_O[static_cast<size_t>(ti)];
    const Vector3d &a = vertices_O[static_cast<size_t>(t[0])], &b = vertices_O[static_cast<size_t>(t[1])],
                   &c = vertices_O[static_cast<size_t>(t[2])];
    poly.assign({a, b, c});
    for (const auto& [n, d] : planes) {
      next.clear();
      for (size_t i = 0; i < poly.size() && !poly.empty(); ++i) {
        const Vector3d& p = poly[i];
        const Vector3d& q = poly[(i + 1) % poly.size()];
        const double sp = n.dot(p) - d, sq = n.dot(q) - d;
        if (sp <= 0.0) next.push_back(p);
        if ((sp < 0.0 && sq > 0.0) || (sp > 0.0 && sq < 0.0)) next.push_back(p + (q - p) * (sp / (sp - sq)));
      }
      poly.swap(next);
      if (poly.empty()) break;
    }
    // the depth (distance to the nearest face) is concave over the polygon: its corners, its
    // centroid and the points halfway from the centroid to the corners and the edge middles
    if (poly.empty()) continue;
    Vector3d centroid = Vector3d::Zero();
    for (const Vector3d& v : poly) centroid += v;
    centroid /= static_cast<double>(poly.size());
    auto probe = [&](const Vector3d& v) {
      double depth = std::numeric_limits<double>::infinity();
      for (const auto& [n, d] : planes) depth = std::min(depth, d - n.dot(v));
      if (depth > 0.0 && -depth < best) {
        best = -depth;
        *at = v;
      }
    };
    probe(centroid);
    for (size_t i = 0; i < poly.size(); ++i) {
      const Vector3d mid = 0.5 * (poly[i] + poly[(i + 1) % poly.size()]);
      probe(poly[i]);
      probe(0.5 * (poly[i] + centroid));
      probe(0.5 * (mid + centroid));
    }
  }
  return best;
}

}  // namespace

std::vector<ColliderClearance> hand_clearances(const HandModel& hand, const KinematicState& state,
                                               const MeshDistance& object, const Eigen::Isometry3d& X_OH,
                                               const HandClearanceOptions& options) {
  auto positive = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw InputError(std::string("hand clearance option ") + name + " must be finite and > 0, got " + format_number(v));
  };
  positive(options.max_gap, "max_gap");
  positive(options.capsule_step, "capsule_step");
  positive(options.convex_step, "convex_step");
  auto frame = [&](int link) -> Eigen::Isometry3d {
    return X_OH * (link < 0 ? Eigen::Isometry3d::Identity() : state.X_BL[static_cast<size_t>(link)]);
  };
  auto finger_of = [&](int link) { return link < 0 ? -1 : static_cast<int>(hand.joint_finger[static_cast<size_t>(link)]); };
  std::vector<ColliderClearance> out;
  for (const HandCapsule& c : hand.capsules) {
    if (!options.capsules) break;
    if (options.finger != -2 && finger_of(c.link) != options.finger) continue;
    ColliderClearance cc;
    cc.name = c.name;
    cc.capsule = true;
    cc.link = c.link;
    cc.finger = finger_of(c.link);
    const Eigen::Isometry3d X = frame(c.link);
    const double far = c.radius + options.max_gap;
    const double d = segment_min(object, X * c.p0_L, X * c.p1_L, options.capsule_step, far, &cc.p_O);
    cc.gap = d >= far ? std::numeric_limits<double>::infinity() : d - c.radius;
    out.push_back(cc);
  }
  const std::vector<Vector3d>& vertices = object.vertices();
  const std::vector<Eigen::Vector3i>& triangles = object.triangles();
  for (const HandConvex& c : hand.convexes) {
    if (!options.convexes) break;
    ColliderClearance cc;
    cc.name = c.name;
    cc.capsule = false;
    cc.link = c.link;
    cc.finger = -1;
    const Eigen::Isometry3d X = frame(c.link);
    std::vector<Vector3d> pts;
    pts.reserve(c.points_L.size());
    for (const Vector3d& p : c.points_L) pts.push_back(X * p);
    const double d = convex_gap(object, vertices, triangles, pts, c.triangles, options.convex_step, options.max_gap, &cc.p_O);
    cc.gap = d >= options.max_gap ? std::numeric_limits<double>::infinity() : d;
    out.push_back(cc);
  }
  return out;
}

double deepest_overlap(const std::vector<ColliderClearance>& clearances, int* index) {
  double worst = 0.0;
  int at = -1;
  for (size_t i = 0; i < clearances.size(); ++i) {
    if (-clearances[i].gap > worst) {
      worst = -clearances[i].gap;
      at = static_cast<int>(i);
    }
  }
  if (index) *index = at;
  return worst;
}

std::vector<ColliderClearance> hand_plane_clearances(const HandModel& hand, const KinematicState& state,
                                                     const Eigen::Isometry3d& X_WH, const Eigen::Vector3d& n_W,
                                                     double d) {
  if (!n_W.allFinite() || std::abs(n_W.norm() - 1.0) > 1e-6 || !std::isfinite(d))
    throw InputError("hand_plane_clearances: the plane's normal must be a unit vector and its offset finite");
  std::vector<ColliderClearance> out;
  auto pose = [&](int link) { return link < 0 ? X_WH : Eigen::Isometry3d(X_WH * state.X_BL[static_cast<size_t>(link)]); };
  // the palm prisms count as palm (finger -1), as in hand_clearances
  auto entry = [&](const std::string& name, bool capsule, int link) {
    ColliderClearance c;
    c.name = name;
    c.capsule = capsule;
    c.link = link;
    c.finger = !capsule || link < 0 ? -1 : static_cast<int>(hand.joint_finger[static_cast<size_t>(link)]);
    return c;
  };
  for (const HandCapsule& cap : hand.capsules) {
    const Eigen::Isometry3d X = pose(cap.link);
    ColliderClearance c = entry(cap.name, true, cap.link);
    for (const Eigen::Vector3d& p_L : {cap.p0_L, cap.p1_L}) {
      const Eigen::Vector3d p = X * p_L;
      const double h = n_W.dot(p) - d - cap.radius;
      if (h < c.gap) {
        c.gap = h;
        c.p_O = p - cap.radius * n_W;
      }
    }
    out.push_back(c);
  }
  for (const HandConvex& cv : hand.convexes) {
    const Eigen::Isometry3d X = pose(cv.link);
    ColliderClearance c = entry(cv.name, false, cv.link);
    for (const Eigen::Vector3d& p_L : cv.points_L) {
      const Eigen::Vector3d p = X * p_L;
      const double h = n_W.dot(p) - d;
      if (h < c.gap) {
        c.gap = h;
        c.p_O = p;
      }
    }
    out.push_back(c);
  }
  return out;
}

}  // namespace gs
