// phys_solver.h: the hold test's multibody constraint solver (fixed solver bodies, warm-started
// friction rows, compact rows)
#include "phys_solver.h"

#include <BulletCollision/NarrowPhaseCollision/btPersistentManifold.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>

#include <algorithm>
#include <atomic>

namespace gs {
namespace {
std::atomic<long> g_compact_solves{0};
}  // namespace

long phys_solver_compact_solves() { return g_compact_solves.load(); }

void PhysSolver::convertContacts(btPersistentManifold** manifolds, int num_manifolds, const btContactSolverInfo& info) {
  // the one-sided joint motors (PhysMotor) act against the fixed solver body, which the base
  // creates only when a static body takes part (none here: the hand is a fixed-base
  // multibody, the object dynamic)
  if (m_fixedBodyId < 0) {
    m_fixedBodyId = m_tmpSolverBodyPool.size();
    btSolverBody& fixed = m_tmpSolverBodyPool.expandNonInitializing();
    initSolverBody(&fixed, nullptr, info.m_timeStep);
  }
  const bool warm = factor_ > 0.0 && (info.m_solverMode & SOLVER_USE_ARTICULATED_WARMSTARTING) != 0;
  if (warm) {
    // the base conversion takes the directions btPlaneSpace1(normal): express each point's
    // last lateral impulse in those directions
    for (int i = 0; i < num_manifolds; ++i) {
      btPersistentManifold* m = manifolds[i];
      for (int j = 0; j < m->getNumContacts(); ++j) {
        btManifoldPoint& cp = m->getContactPoint(j);
        const btVector3 v = cp.m_appliedImpulseLateral1 * cp.m_lateralFrictionDir1 +
                            cp.m_appliedImpulseLateral2 * cp.m_lateralFrictionDir2;
        btVector3 d1, d2;
        btPlaneSpace1(cp.m_normalWorldOnB, d1, d2);
        d1.normalize();
        d2.normalize();
        cp.m_appliedImpulseLateral1 = v.dot(d1);
        cp.m_appliedImpulseLateral2 = v.dot(d2);
      }
    }
  }
  btMultiBodyConstraintSolver::convertContacts(manifolds, num_manifolds, info);
  if (!warm) return;
  const bool two = (info.m_solverMode & SOLVER_USE_2_FRICTION_DIRECTIONS) != 0;
  for (int i = 0; i < m_multiBodyNormalContactConstraints.size(); ++i) {
    const btMultiBodySolverConstraint& c = m_multiBodyNormalContactConstraints[i];
    const auto* cp = static_cast<const btManifoldPoint*>(c.m_originalContactPoint);
    if (cp == nullptr || c.m_frictionIndex < 0 || c.m_frictionIndex >= m_multiBodyFrictionContactConstraints.size())
      continue;
    start(m_multiBodyFrictionContactConstraints[c.m_frictionIndex], factor_ * cp->m_appliedImpulseLateral1);
    if (two && c.m_frictionIndex + 1 < m_multiBodyFrictionContactConstraints.size())
      start(m_multiBodyFrictionContactConstraints[c.m_frictionIndex + 1], factor_ * cp->m_appliedImpulseLateral2);
  }
}

// applies `impulse` on row c before the iterations, the way the base warm-starts its rows:
// on each side the multibody's velocities, or the solver body's
void PhysSolver::start(btMultiBodySolverConstraint& c, btScalar impulse) {
  if (impulse == 0.0) return;
  c.m_appliedImpulse = impulse;
  auto side = [&](btMultiBody* mb, int jac, int dvel, int body, const btVector3& normal, const btVector3& angular) {
    if (mb) {
      btScalar* dv = &m_data.m_deltaVelocitiesUnitImpulse[jac];
      mb->applyDeltaVeeMultiDof2(dv, impulse);
      applyDeltaVee(dv, impulse, dvel, mb->getNumDofs() + 6);
    } else if (body >= 0) {
      btSolverBody& b = m_tmpSolverBodyPool[body];
      b.internalApplyImpulse(normal * b.internalGetInvMass(), angular, impulse);
    }
  };
  side(c.m_multiBodyA, c.m_jacAindex, c.m_deltaVelAindex, c.m_solverBodyIdA, c.m_contactNormal1, c.m_angularComponentA);
  side(c.m_multiBodyB, c.m_jacBindex, c.m_deltaVelBindex, c.m_solverBodyIdB, c.m_contactNormal2, c.m_angularComponentB);
}

// ---------------------------------------------------------------------------------------------
// compact rows
//
// bullet 3.24's multibody iteration (btMultiBodyConstraintSolver::solveSingleIteration), in
// its order: the rigid rows (the base class), the non-contact rows (motors, limits; forwards
// on odd iterations, backwards on even ones, m_numNonContactInnerIterations times), the
// normal contact rows, then with the implicit friction cone the spinning rows, the rolling
// pairs and the friction pairs (each pair clamped to the cone |f| <= mu N), else each
// friction row on its own. a row's update (resolveSingleConstraintRowGeneric):
//   delta = rhs - applied cfm - (J_a dv_a + J_b dv_b) / D,  applied + delta clamped to its
//   bounds, then dv_s += response_s x delta on each side,
// with dv a multibody's velocity changes (m_data.m_deltaVelocities; bullet also keeps the
// same sums in the multibody's m_deltaV, DIRECTLY_UPDATE_VELOCITY_DURING_SOLVER_ITERATIONS,
// written here once at the end) or a solver body's. leaving out a term that is an exact zero
// (a zero jacobian entry, or a velocity no row can change) changes no rounding.

bool PhysSolver::compact_side(Side& s, const btMultiBodySolverConstraint& c, bool side_a,
                              const std::vector<char>& moves) {
  btMultiBody* mb = side_a ? c.m_multiBodyA : c.m_multiBodyB;
  const int body = side_a ? c.m_solverBodyIdA : c.m_solverBodyIdB;
  s.num_jac = s.num_unit = 0;
  s.body = nullptr;
  if (mb) {
    const int n = mb->getNumDofs() + 6;
    const int first = side_a ? c.m_jacAindex : c.m_jacBindex;
    const int vel = side_a ? c.m_deltaVelAindex : c.m_deltaVelBindex;
    const btScalar* jac = &m_data.m_jacobians[first];
    const btScalar* unit = &m_data.m_deltaVelocitiesUnitImpulse[first];
    for (int i = 0; i < n; ++i) {
      if (unit[i] != 0) {
        if (s.num_unit == Side::kMaxEntries) return false;
        s.unit_index[s.num_unit] = vel + i;
        s.unit[s.num_unit++] = unit[i];
      }
      // a jacobian entry matters where it is nonzero and its velocity is not an exact zero
      // that no row changes
      if (jac[i] != 0 && (moves[static_cast<size_t>(vel + i)] || m_data.m_deltaVelocities[vel + i] != 0)) {
        if (s.num_jac == Side::kMaxEntries) return false;
        s.jac_index[s.num_jac] = vel + i;
        s.jac[s.num_jac++] = jac[i];
      }
    }
    if (std::find(bodies_.begin(), bodies_.end(), mb) == bodies_.end()) {
      bodies_.push_back(mb);
      body_offsets_.push_back(vel);
    }
    mb->setPosUpdated(false);
  } else if (body >= 0) {
    btSolverBody& b = m_tmpSolverBodyPool[body];
    // a solver body without a rigid body (the fixed one) never changes velocity: its terms
    // are exact zeros
    if (b.m_originalBody == nullptr) return true;
    s.body = &b;
    s.normal = side_a ? c.m_contactNormal1 : c.m_contactNormal2;
    s.cross = side_a ? c.m_relpos1CrossNormal : c.m_relpos2CrossNormal;
    s.linear = s.normal * b.internalGetInvMass();
    s.angular = side_a ? c.m_angularComponentA : c.m_angularComponentB;
  }
  return true;
}

bool PhysSolver::compact_build(const btContactSolverInfo& info) {
  cone_ = (info.m_solverMode & SOLVER_USE_2_FRICTION_DIRECTIONS) != 0 &&
          (info.m_solverMode & SOLVER_DISABLE_IMPLICIT_CONE_FRICTION) == 0;
  // the pairs must pair up (bullet would read past the end otherwise)
  if (cone_ && (m_multiBodyTorsionalFrictionContactConstraints.size() % 2 != 0 ||
                m_multiBodyFrictionContactConstraints.size() % 2 != 0))
    return false;
  bodies_.clear();
  body_offsets_.clear();
  btMultiBodyConstraintArray* sources[5] = {&m_multiBodyNonContactConstraints, &m_multiBodyNormalContactConstraints,
                                            &m_multiBodySpinningFrictionContactConstraints,
                                            &m_multiBodyTorsionalFrictionContactConstraints,
                                            &m_multiBodyFrictionContactConstraints};
  std::vector<Row>* lists[5] = {&non_contact_, &normal_, &spinning_, &torsional_, &friction_};
  // the velocities some row changes (a nonzero response entry)
  std::vector<char>& moves = moves_;
  moves.assign(static_cast<size_t>(m_data.m_deltaVelocities.size()), 0);
  for (btMultiBodyConstraintArray* src : sources)
    for (int i = 0; i < src->size(); ++i) {
      const btMultiBodySolverConstraint& c = (*src)[i];
      for (int side = 0; side < 2; ++side) {
        btMultiBody* mb = side == 0 ? c.m_multiBodyA : c.m_multiBodyB;
        if (!mb) continue;
        const int first = side == 0 ? c.m_jacAindex : c.m_jacBindex;
        const int vel = side == 0 ? c.m_deltaVelAindex : c.m_deltaVelBindex;
        const btScalar* unit = &m_data.m_deltaVelocitiesUnitImpulse[first];
        for (int k = 0; k < mb->getNumDofs() + 6; ++k)
          if (unit[k] != 0) moves[static_cast<size_t>(vel + k)] = 1;
      }
    }
  for (int l = 0; l < 5; ++l) {
    btMultiBodyConstraintArray& src = *sources[l];
    std::vector<Row>& dst = *lists[l];
    dst.resize(static_cast<size_t>(src.size()));
    for (int i = 0; i < src.size(); ++i) {
      btMultiBodySolverConstraint& c = src[i];
      Row& r = dst[static_cast<size_t>(i)];
      r.rhs = c.m_rhs;
      r.cfm = c.m_cfm;
      r.jac_diag_inv = c.m_jacDiagABInv;
      r.lower = c.m_lowerLimit;
      r.upper = c.m_upperLimit;
      r.applied = btScalar(c.m_appliedImpulse);
      r.friction = c.m_friction;
      r.normal = c.m_frictionIndex;
      r.source = &c;
      if (!compact_side(r.a, c, true, moves) || !compact_side(r.b, c, false, moves)) return false;
    }
  }
  // the velocity changes stay where they are during the iterations (no row adds any)
  dv_ = m_data.m_deltaVelocities.size() > 0 ? &m_data.m_deltaVelocities[0] : nullptr;
  // bullet's two copies of each multibody's velocity changes must agree before the first
  // iteration (they get the same updates), else iterate the way bullet does
  for (size_t k = 0; k < bodies_.size(); ++k) {
    const btScalar* mine = bodies_[k]->getDeltaVelocityVector();
    const int n = bodies_[k]->getNumDofs() + 6;
    for (int i = 0; i < n; ++i)
      if (!(mine[i] == m_data.m_deltaVelocities[body_offsets_[k] + i])) return false;
  }
  return true;
}

namespace {

// J dv of one side, summed in bullet's order (from 0, the entries in index order)
inline __attribute__((always_inline)) btScalar phys_dot(const PhysSolverSide& s, const btScalar* dv) {
  btScalar d = 0;
  if (s.num_jac > 0) {
    for (int k = 0; k < s.num_jac; ++k) d += s.jac[k] * dv[s.jac_index[k]];
  } else if (s.body) {
    d += s.normal.dot(s.body->internalGetDeltaLinearVelocity()) + s.cross.dot(s.body->internalGetDeltaAngularVelocity());
  }
  return d;
}

// dv += response x impulse on one side
inline __attribute__((always_inline)) void phys_apply(const PhysSolverSide& s, btScalar* dv, btScalar impulse) {
  if (s.num_unit > 0) {
    for (int k = 0; k < s.num_unit; ++k) dv[s.unit_index[k]] += s.unit[k] * impulse;
  } else if (s.body) {
    s.body->internalApplyImpulse(s.linear, s.angular, impulse);
  }
}

// a row's impulse change before its bounds: rhs - applied cfm - (J_a dv_a + J_b dv_b) / D
inline __attribute__((always_inline)) btScalar phys_unclamped(const PhysSolverRow& r, const btScalar* dv) {
  btScalar delta = r.rhs - r.applied * r.cfm;
  const btScalar da = phys_dot(r.a, dv), db = phys_dot(r.b, dv);
  delta -= da * r.jac_diag_inv;
  delta -= db * r.jac_diag_inv;
  return delta;
}

// the row's impulse applied + delta (= sum) kept in [lo, hi]; delta becomes the change made
inline __attribute__((always_inline)) void phys_clamp(PhysSolverRow& r, btScalar sum, btScalar lo, btScalar hi,
                                                      btScalar& delta) {
  if (sum < lo) {
    delta = lo - r.applied;
    r.applied = lo;
  } else if (sum > hi) {
    delta = hi - r.applied;
    r.applied = hi;
  } else {
    r.applied = sum;
  }
}

}  // namespace

btScalar PhysSolver::compact_resolve(Row& r) {
  btScalar* dv = dv_;
  btScalar delta = phys_unclamped(r, dv);
  phys_clamp(r, r.applied + delta, r.lower, r.upper, delta);
  phys_apply(r.a, dv, delta);
  phys_apply(r.b, dv, delta);
  return delta / r.jac_diag_inv;
}

// two friction (or rolling) rows of one contact clamped together to the cone
// |(f_a, f_b)| <= mu N, the clamp in bullet's form (the angle's sine and cosine)
btScalar PhysSolver::compact_cone(Row& ra, Row& rb) {
  btScalar* dv = dv_;
  btScalar delta_b = phys_unclamped(rb, dv);
  const btScalar sum_b = rb.applied + delta_b;
  btScalar delta_a = phys_unclamped(ra, dv);
  const btScalar sum_a = ra.applied + delta_a;
  if (sum_a * sum_a + sum_b * sum_b >= ra.lower * rb.lower) {
    // with zero bounds (a contact without normal impulse) both clips are |0 x finite| = +0
    // whatever the angle: bullet's numbers without its atan2, sin and cos
    btScalar clip_a = 0, clip_b = 0;
    if (ra.lower != 0 || rb.lower != 0) {
      const btScalar angle = btAtan2(sum_a, sum_b);
      clip_a = btFabs(ra.lower * btSin(angle));
      clip_b = btFabs(rb.lower * btCos(angle));
    }
    phys_clamp(ra, sum_a, -clip_a, clip_a, delta_a);
    phys_clamp(rb, sum_b, -clip_b, clip_b, delta_b);
  } else {
    ra.applied = sum_a;
    rb.applied = sum_b;
  }
  phys_apply(ra.a, dv, delta_a);
  phys_apply(ra.b, dv, delta_a);
  phys_apply(rb.a, dv, delta_b);
  phys_apply(rb.b, dv, delta_b);
  return delta_a / ra.jac_diag_inv + delta_b / rb.jac_diag_inv;
}

btScalar PhysSolver::solveSingleIteration(int iteration, btCollisionObject** bodies, int num_bodies,
                                          btPersistentManifold** manifolds, int num_manifolds,
                                          btTypedConstraint** constraints, int num_constraints,
                                          const btContactSolverInfo& info, btIDebugDraw* draw) {
  if (iteration == 0) {
    compact_active_ = compact_ && compact_build(info);
    if (compact_active_) ++g_compact_solves;
  }
  if (!compact_active_)
    return btMultiBodyConstraintSolver::solveSingleIteration(iteration, bodies, num_bodies, manifolds, num_manifolds,
                                                             constraints, num_constraints, info, draw);
  // the rigid rows (none in the hold test's worlds)
  btScalar residual = btSequentialImpulseConstraintSolver::solveSingleIteration(
      iteration, bodies, num_bodies, manifolds, num_manifolds, constraints, num_constraints, info, draw);
  const bool solve = iteration < info.m_numIterations;

  // the non-contact rows, alternating direction
  btScalar non_contact = 0;
  const int nn = static_cast<int>(non_contact_.size());
  for (int inner = 0; inner < info.m_numNonContactInnerIterations; ++inner) {
    non_contact = 0;
    for (int j = 0; j < nn; ++j) {
      const btScalar d = compact_resolve(non_contact_[static_cast<size_t>(iteration & 1 ? j : nn - 1 - j)]);
      non_contact = btMax(non_contact, d * d);
    }
  }
  residual = btMax(residual, non_contact);

  // the normal contact rows
  for (Row& r : normal_) {
    const btScalar d = solve ? compact_resolve(r) : btScalar(0);
    residual = btMax(residual, d * d);
  }
  if (!solve) return residual;

  // friction: its bounds from the normal row's impulse. rows one at a time where the normal
  // row pushes; pairs clamped to the cone (the rolling pairs only where the normal row
  // pushes, the friction pairs always: bullet's conditions)
  auto bound = [&](Row& r, btScalar total) {
    r.lower = -(r.friction * total);
    r.upper = r.friction * total;
  };
  auto singles = [&](std::vector<Row>& rows) {
    for (Row& r : rows) {
      const btScalar total = normal_[static_cast<size_t>(r.normal)].applied;
      if (total > 0) {
        bound(r, total);
        const btScalar d = compact_resolve(r);
        residual = btMax(residual, d * d);
      }
    }
  };
  auto pairs = [&](std::vector<Row>& rows, bool loaded_only) {
    for (size_t j = 0; j + 1 < rows.size(); j += 2) {
      Row& ra = rows[j];
      Row& rb = rows[j + 1];
      const btScalar total = normal_[static_cast<size_t>(ra.normal)].applied;
      if ((total > 0 || !loaded_only) && ra.normal == rb.normal) {
        bound(ra, total);
        bound(rb, total);
        const btScalar d = compact_cone(ra, rb);
        residual = btMax(residual, d * d);
      }
    }
  };
  if (cone_) {
    singles(spinning_);
    pairs(torsional_, true);
    pairs(friction_, false);
  } else {
    singles(friction_);
  }
  return residual;
}

btScalar PhysSolver::solveGroupCacheFriendlyFinish(btCollisionObject** bodies, int num_bodies,
                                                   const btContactSolverInfo& info) {
  if (compact_active_) {
    // the rows' impulses and bounds, and the multibodies' second copy of their velocity
    // changes (bullet's m_deltaV, which the world applies after the solve)
    for (std::vector<Row>* list : {&non_contact_, &normal_, &spinning_, &torsional_, &friction_})
      for (const Row& r : *list) {
        r.source->m_appliedImpulse = r.applied;
        r.source->m_lowerLimit = r.lower;
        r.source->m_upperLimit = r.upper;
      }
    for (size_t k = 0; k < bodies_.size(); ++k) {
      // getDeltaVelocityVector() is bullet's m_deltaV storage, const only in its interface
      auto* mine = const_cast<btScalar*>(bodies_[k]->getDeltaVelocityVector());
      const int n = bodies_[k]->getNumDofs() + 6;
      for (int i = 0; i < n; ++i) mine[i] = m_data.m_deltaVelocities[body_offsets_[k] + i];
    }
    compact_active_ = false;
  }
  return btMultiBodyConstraintSolver::solveGroupCacheFriendlyFinish(bodies, num_bodies, info);
}

}  // namespace gs
