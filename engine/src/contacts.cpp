// contacts.h: a hand's contacts with an object from Bullet's manifolds and the sphere sensors,
// merged per link, with finite unit normals (the exact mesh normal where Bullet left none)
#include <graspsim/engine/contacts.h>
#include <graspsim/planner/error.h>
#include <graspsim/planner/mesh_distance.h>

#include <btBulletDynamicsCommon.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include <algorithm>
#include <cmath>
#include <tuple>

namespace gs {
namespace {

Eigen::Vector3d contacts_eig(const btVector3& v) { return {v.x(), v.y(), v.z()}; }

std::string contacts_link_name(const HandModel& m, int link) {
  if (link < 0) return "palm";
  return m.tree.joints[link].name + " " + m.labels[link];
}

// merges the points of each link that lie within radius of a cluster's first point
std::vector<WorldContact> contacts_merge(const std::vector<WorldContact>& raw, double radius) {
  std::vector<WorldContact> out;
  std::vector<Eigen::Vector3d> p_sum, n_sum;
  std::vector<double> f_sum;
  for (const WorldContact& c : raw) {
    int hit = -1;
    for (size_t k = 0; k < out.size() && hit < 0; ++k)
      if (out[k].link == c.link && (out[k].p_W - c.p_W).norm() < radius) hit = static_cast<int>(k);
    if (hit < 0) {
      out.push_back(c);
      p_sum.push_back(c.p_W);
      n_sum.push_back(c.n_W);
      f_sum.push_back(c.normal_force);
      continue;
    }
    WorldContact& m = out[hit];
    p_sum[hit] += c.p_W;
    n_sum[hit] += c.n_W;
    f_sum[hit] += c.normal_force;
    m.count += c.count;
    m.penetration = std::max(m.penetration, c.penetration);
    if (m.source != c.source) m.source = ContactSource::kMerged;
  }
  for (size_t k = 0; k < out.size(); ++k) {
    out[k].p_W = p_sum[k] / static_cast<double>(out[k].count);
    // opposite normals can cancel (a link touching both sides of a thin part): then the
    // cluster keeps its first point's unit normal
    if (n_sum[k].norm() > 1e-6 * static_cast<double>(out[k].count)) out[k].n_W = n_sum[k].normalized();
    out[k].normal_force = f_sum[k];
  }
  return out;
}

// a unit normal into the object for a raw contact at p_W, or false when there is none: the
// given normal when it is a finite non-zero vector, else the exact mesh normal at the closest
// surface point (bullet's manifolds carry a zero normal when the penetration solver finds no
// separating direction, e.g. a capsule axis deep inside a hull)
bool contacts_unit_normal(const MeshDistance& dist, const Eigen::Isometry3d& X_WO, const Eigen::Vector3d& p_W,
                          Eigen::Vector3d* n_W) {
  const double len = n_W->norm();
  if (std::isfinite(len) && len > 1e-9) {
    *n_W /= len;
    return true;
  }
  const MeshDistanceResult r = dist.query(X_WO.inverse() * p_W);
  const Eigen::Vector3d n = -(X_WO.linear() * r.normal);
  if (!(n.norm() > 1e-9) || !n.allFinite()) return false;
  *n_W = n.normalized();
  return true;
}

}  // namespace

const char* contact_source_name(ContactSource s) {
  switch (s) {
    case ContactSource::kManifold: return "manifold";
    case ContactSource::kSensor: return "sensor";
    case ContactSource::kMerged: return "merged";
  }
  return "?";
}

std::vector<WorldContact> world_contacts(World& world, int hand, int object, const ContactOptions& options) {
  if (!(options.touch_tolerance >= 0.0) || !(options.merge_radius >= 0.0))
    throw InputError("contact options: touch_tolerance and merge_radius must be >= 0");
  const HandModel& model = world.hand_model(hand);
  btRigidBody* body = world.bullet_object(object);
  std::vector<WorldContact> raw;

  // bullet's manifolds for the current poses
  if (options.use_manifolds) {
    btMultiBodyDynamicsWorld* bw = world.bullet_world();
    bw->performDiscreteCollisionDetection();
    btDispatcher* dispatcher = bw->getDispatcher();
    for (int i = 0; i < dispatcher->getNumManifolds(); ++i) {
      btPersistentManifold* man = dispatcher->getManifoldByIndexInternal(i);
      const btCollisionObject* a = man->getBody0();
      const btCollisionObject* b = man->getBody1();
      const bool object_is_a = a == body;
      if (!object_is_a && b != body) continue;
      const btCollisionObject* other = object_is_a ? b : a;
      const int link = world.hand_collider_link(hand, other);
      if (link < -1) continue;
      for (int k = 0; k < man->getNumContacts(); ++k) {
        const btManifoldPoint& pt = man->getContactPoint(k);
        if (pt.getDistance() > options.touch_tolerance) continue;
        WorldContact c;
        c.link = link;
        c.link_name = contacts_link_name(model, c.link);
        c.source = ContactSource::kManifold;
        c.p_W = contacts_eig(object_is_a ? pt.getPositionWorldOnA() : pt.getPositionWorldOnB());
        // normalWorldOnB points from B towards A
        const Eigen::Vector3d nB = contacts_eig(pt.m_normalWorldOnB);
        c.n_W = object_is_a ? nB : Eigen::Vector3d(-nB);
        c.penetration = -pt.getDistance();
        c.normal_force = pt.getAppliedImpulse() / world.options().time_step;
        if (!contacts_unit_normal(world.object_distance(object), world.object_pose(object), c.p_W, &c.n_W)) continue;
        raw.push_back(c);
      }
    }
  }

  // sensor spheres against the exact object surface
  if (options.use_sensors) {
    const MeshDistance& dist = world.object_distance(object);
    const Eigen::Isometry3d X_WO = world.object_pose(object);
    const Eigen::Isometry3d X_OW = X_WO.inverse();
    for (const HandSensor& s : model.sensors) {
      const Eigen::Vector3d p_W = world.hand_link_pose(hand, s.link) * s.p_L;
      const MeshDistanceResult r = dist.query(X_OW * p_W);
      if (r.signed_distance - s.radius > options.touch_tolerance) continue;
      WorldContact c;
      c.link = s.link;
      c.link_name = contacts_link_name(model, s.link);
      c.source = ContactSource::kSensor;
      c.p_W = X_WO * r.closest;
      c.n_W = -(X_WO.linear() * r.normal);
      c.penetration = s.radius - r.signed_distance;
      if (!contacts_unit_normal(dist, X_WO, c.p_W, &c.n_W)) continue;
      raw.push_back(c);
    }
  }
  // a canonical order before merging: bullet's manifold order (and so the clusters) would
  // otherwise depend on the order in which pairs and points were found
  std::stable_sort(raw.begin(), raw.end(), [](const WorldContact& a, const WorldContact& b) {
    return std::make_tuple(a.link, static_cast<int>(a.source), a.p_W.x(), a.p_W.y(), a.p_W.z()) <
           std::make_tuple(b.link, static_cast<int>(b.source), b.p_W.x(), b.p_W.y(), b.p_W.z());
  });
  return contacts_merge(raw, options.merge_radius);
}

PenetrationReport world_penetration(World& world, int hand, int object) {
  ContactOptions o;
  o.touch_tolerance = 0.0;
  o.merge_radius = 0.0;
  PenetrationReport rep;
  std::vector<int> links;
  for (const WorldContact& c : world_contacts(world, hand, object, o)) {
    if (c.penetration <= 0.0) continue;
    bool seen = false;
    for (int l : links) seen |= l == c.link;
    if (!seen) links.push_back(c.link);
    if (c.penetration > rep.max_depth) {
      rep.max_depth = c.penetration;
      rep.link = c.link;
      rep.link_name = c.link_name;
    }
  }
  rep.overlapping_links = static_cast<int>(links.size());
  return rep;
}

}  // namespace gs
