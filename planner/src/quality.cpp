// Grasp wrench construction (thesis Eq. 6.3-6.9), object reference point and torque scale,
// and the public quality functions on top of the exact solver (quality_solver.cpp).
#include <graspsim/planner/quality.h>

#include <graspsim/planner/error.h>
#include <graspsim/planner/mesh_properties.h>
#include <graspsim/planner/quality_qhull.h>

#include "quality_solver.h"

#include <Eigen/Geometry>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>

namespace gs {
namespace {

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string vec3(const Eigen::Vector3d& v) {
  return "[" + num(v.x()) + ", " + num(v.y()) + ", " + num(v.z()) + "]";
}

double elapsed_ms(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
      .count();
}

// fills the measure fields of result from the solver's answer
void fill_from_depth(const quality_internal::DepthResult& d, int dim, QualityResult* r) {
  using quality_internal::DepthKind;
  r->dimension = dim;
  r->rank = d.rank;
  r->support_queries = d.support_queries;
  r->facets_created = d.facets_created;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  switch (d.kind) {
    case DepthKind::kInside:
      r->status = QualityStatus::kOk;
      r->epsilon = d.signed_distance;
      r->signed_distance = d.signed_distance;
      r->force_closure = true;
      break;
    case DepthKind::kBoundary:
    case DepthKind::kOutside:
      r->status = QualityStatus::kOk;
      r->epsilon = 0.0;
      r->signed_distance = d.signed_distance;
      r->force_closure = false;
      break;
    case DepthKind::kFlat:
      r->status = QualityStatus::kDegenerate;
      r->epsilon = 0.0;
      r->signed_distance = d.signed_distance;
      r->force_closure = false;
      r->message = d.message.empty() ? "the wrench set spans only " + std::to_string(d.rank) +
                                           " of " + std::to_string(dim) + " dimensions"
                                     : d.message;
      break;
    case DepthKind::kFailed:
      r->status = QualityStatus::kFailed;
      r->epsilon = nan;
      r->signed_distance = nan;
      r->force_closure = false;
      r->message = d.message;
      break;
  }
  if (d.kind != DepthKind::kFailed) r->weakest_direction = d.direction;
}

void check_wrench_set(const std::vector<Eigen::VectorXd>& wrenches) {
  if (wrenches.empty()) throw InputError("wrenches: the wrench set is empty");
  const auto dim = wrenches.front().size();
  if (dim != 3 && dim != 6)
    throw InputError("wrenches[0]: a wrench must have 6 numbers (3 in planar mode), got " +
                     std::to_string(dim));
  for (std::size_t i = 0; i < wrenches.size(); ++i) {
    if (wrenches[i].size() != dim)
      throw InputError("wrenches[" + std::to_string(i) + "]: has " +
                       std::to_string(wrenches[i].size()) + " numbers, wrenches[0] has " +
                       std::to_string(dim));
    for (int k = 0; k < dim; ++k)
      if (!std::isfinite(wrenches[i](k)))
        throw InputError("wrenches[" + std::to_string(i) + "][" + std::to_string(k) +
                         "]: not a finite number: " + num(wrenches[i](k)));
  }
}

void add_volume(const std::vector<Eigen::VectorXd>& w, QualityResult* r) {
  double vol = 0.0;
  std::string msg;
  if (wrench_hull_volume_qhull(w, &vol, &msg))
    r->volume = vol;
  else
    r->warnings.push_back("volume not computed: " + msg);
}

}  // namespace

const char* to_string(QualityStatus status) {
  switch (status) {
    case QualityStatus::kOk:
      return "ok";
    case QualityStatus::kDegenerate:
      return "degenerate";
    case QualityStatus::kFailed:
      return "failed";
  }
  return "failed";
}

ObjectReference object_reference(const TriangleMesh& object) {
  if (object.vertices.empty() || object.triangles.empty())
    throw InputError("object '" + object.name + "': the mesh has no vertices or triangles");
  const MeshProperties mp = mesh_properties(object);
  ObjectReference ref;
  const double ext = std::max(mp.max_extent, 1e-300);
  const bool usable_volume =
      mp.closed && std::abs(mp.signed_volume) > 1e-9 * ext * ext * ext;
  if (usable_volume) {
    ref.closed = true;
    ref.com = mp.volume_centroid;
    if (mp.signed_volume < 0.0)
      ref.warnings.push_back("object '" + object.name +
                             "': closed mesh with inward-facing triangles (negative volume "
                             "" + num(mp.signed_volume) + " m^3); centroid still used");
  } else {
    ref.closed = false;
    ref.com = mp.area_centroid;
    ref.warnings.push_back(
        "object '" + object.name + "': " +
        (mp.closed ? std::string("closed mesh with (near) zero volume")
                   : "open mesh (" + std::to_string(mp.boundary_edges) + " boundary edges)") +
        ": the area centroid is used as the centre of mass");
  }
  double L = 0.0;
  for (const auto& v : object.vertices) L = std::max(L, (v - ref.com).norm());
  ref.torque_scale = L;
  return ref;
}

GraspWrenches grasp_wrenches(const std::vector<Contact>& contacts,
                             const QualityOptions& options) {
  if (contacts.empty()) throw InputError("contacts: a grasp needs at least one contact");
  if (!std::isfinite(options.mu) || options.mu < 0.0)
    throw InputError("mu: friction coefficient must be finite and >= 0, got " +
                     num(options.mu));
  if (!options.planar && (options.edges < 3 || options.edges > 1024))
    throw InputError("edges: friction pyramid edges must be in [3, 1024], got " +
                     std::to_string(options.edges));
  if (options.com && !options.com->allFinite())
    throw InputError("com: not finite: " + vec3(*options.com));
  if (options.torque_scale &&
      (!std::isfinite(*options.torque_scale) || *options.torque_scale <= 0.0))
    throw InputError("torque_scale: must be finite and > 0, got " +
                     num(*options.torque_scale));
  GraspWrenches out;
  out.com = options.com.value_or(Eigen::Vector3d::Zero());
  if (options.planar) out.com.z() = 0.0;
  // validated unit normals
  std::vector<Eigen::Vector3d> normals(contacts.size());
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    const std::string name = "contacts[" + std::to_string(i) + "]";
    const Contact& c = contacts[i];
    if (!c.p.allFinite()) throw InputError(name + ".p: not finite: " + vec3(c.p));
    if (!c.n.allFinite()) throw InputError(name + ".n: not finite: " + vec3(c.n));
    const double len = c.n.norm();
    if (!(len >= 1e-9)) throw InputError(name + ".n: zero normal: " + vec3(c.n));
    if (options.planar && std::abs(c.n.z()) > 1e-9 * len)
      throw InputError(name + ".n: a planar contact normal must have n.z = 0: " + vec3(c.n));
    if (std::abs(len - 1.0) > 1e-6)
      out.warnings.push_back(name + ".n: length " + num(len) + " normalised to 1");
    normals[i] = c.n / len;
    if (options.planar) {
      normals[i].z() = 0.0;
      normals[i].normalize();
    }
  }
  // torque scale: given, else the largest moment arm over the contacts
  auto arm = [&](const Eigen::Vector3d& p) {
    Eigen::Vector3d r = p - out.com;
    if (options.planar) r.z() = 0.0;
    return r;
  };
  if (options.torque_scale) {
    out.torque_scale = *options.torque_scale;
  } else {
    double L = 0.0;
    for (const auto& c : contacts) L = std::max(L, arm(c.p).norm());
    if (!(L > 0.0)) {
      L = 1.0;
      out.warnings.push_back(
          "torque_scale: every contact is at the centre of mass; L = 1 m is used");
    }
    out.torque_scale = L;
  }
  const double invL = 1.0 / out.torque_scale;
  const double mu = options.mu;
  if (options.planar) {
    out.wrenches.reserve(2 * contacts.size());
    for (std::size_t i = 0; i < contacts.size(); ++i) {
      const Eigen::Vector2d n = normals[i].head<2>();
      const Eigen::Vector2d t(-n.y(), n.x());
      const Eigen::Vector3d r = arm(contacts[i].p);
      for (int sgn : {1, -1}) {
        const Eigen::Vector2d f = n + (sgn * mu) * t;
        Eigen::VectorXd w(3);
        w << f.x(), f.y(), (r.x() * f.y() - r.y() * f.x()) * invL;
        out.wrenches.push_back(w);
      }
    }
    return out;
  }
  if (!std::isfinite(options.torsional) || options.torsional < 0.0)
    throw InputError("torsional: soft-finger coefficient must be finite and >= 0 (m), got " + num(options.torsional));
  const int m = options.edges;
  out.wrenches.reserve(static_cast<std::size_t>(m + 2) * contacts.size());
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    const Eigen::Vector3d& n = normals[i];
    // the coordinate axis least aligned with n (first on ties)
    int ax = 0;
    for (int k = 1; k < 3; ++k)
      if (std::abs(n(k)) < std::abs(n(ax))) ax = k;
    const Eigen::Vector3d t1 = n.cross(Eigen::Vector3d::Unit(ax)).normalized();
    const Eigen::Vector3d t2 = n.cross(t1);
    const Eigen::Vector3d r = arm(contacts[i].p);
    for (int j = 0; j < m; ++j) {
      const double a = 2.0 * std::numbers::pi * j / m;
      const Eigen::Vector3d f = n + mu * (std::cos(a) * t1 + std::sin(a) * t2);
      Eigen::VectorXd w(6);
      w.head<3>() = f;
      w.tail<3>() = r.cross(f) * invL;
      out.wrenches.push_back(w);
    }
    if (options.torsional > 0.0) {
      for (int sgn : {1, -1}) {
        Eigen::VectorXd w(6);
        w.head<3>() = n;
        w.tail<3>() = (r.cross(n) + (sgn * options.torsional) * n) * invL;
        out.wrenches.push_back(w);
      }
    }
  }
  return out;
}

QualityResult wrench_hull_quality(const std::vector<Eigen::VectorXd>& wrenches,
                                  bool compute_volume) {
  const auto t0 = std::chrono::steady_clock::now();
  check_wrench_set(wrenches);
  QualityResult r;
  r.num_wrenches = static_cast<int>(wrenches.size());
  fill_from_depth(quality_internal::hull_depth(wrenches),
                  static_cast<int>(wrenches.front().size()), &r);
  if (compute_volume && r.status != QualityStatus::kFailed) add_volume(wrenches, &r);
  r.time_ms = elapsed_ms(t0);
  return r;
}

QualityResult quality_internal::grasp_quality_with(const std::vector<Contact>& contacts,
                                                  const QualityOptions& options,
                                                  const HullQuality& hull) {
  const auto t0 = std::chrono::steady_clock::now();
  const GraspWrenches gw = grasp_wrenches(contacts, options);
  QualityResult r = hull(gw.wrenches, options.compute_volume);
  r.com = gw.com;
  r.torque_scale = gw.torque_scale;
  r.warnings.insert(r.warnings.begin(), gw.warnings.begin(), gw.warnings.end());
  r.time_ms = elapsed_ms(t0);
  return r;
}

QualityResult grasp_quality(const std::vector<Contact>& contacts,
                            const QualityOptions& options) {
  return quality_internal::grasp_quality_with(contacts, options, wrench_hull_quality);
}

QualityResult grasp_quality(const std::vector<Contact>& contacts,
                            const QualityOptions& options, const TriangleMesh& object) {
  const auto t0 = std::chrono::steady_clock::now();
  QualityOptions o = options;
  std::vector<std::string> warnings;
  if (!o.com || !o.torque_scale) {
    const ObjectReference ref = object_reference(object);
    if (!o.com) {
      o.com = ref.com;
      warnings = ref.warnings;
    }
    if (!o.torque_scale) {
      // L about the com actually used
      double L = 0.0;
      for (const auto& v : object.vertices) L = std::max(L, (v - *o.com).norm());
      if (!(L > 0.0)) throw InputError("object '" + object.name + "': all vertices at com");
      o.torque_scale = L;
    }
  }
  QualityResult r = grasp_quality(contacts, o);
  r.warnings.insert(r.warnings.begin(), warnings.begin(), warnings.end());
  r.time_ms = elapsed_ms(t0);
  return r;
}

}  // namespace gs
