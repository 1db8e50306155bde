// Contact forces by linear programming (GLPK): the squeeze a hand can press without pushing the
// object (an internal force: no net force or torque on the object), and the largest disturbance
// along a direction that the contacts can balance within given normal forces (the analytic
// breakaway load, docs/physics.md "Breakaway loads").
//
// Contacts are those of quality.h (p, n into the object, one common frame). The force contact i
// puts on the object is f_i = fn_i n_i + ft_i (ft_i tangent) and a moment m_i n_i about its
// normal, with fn_i >= 0, |ft_i| <= mu fn_i (the circular cone as an inscribed polygon of
// `sides` sides) and |m_i| <= torsional fn_i (soft finger). The two limits are independent, as
// bullet's lateral and spinning friction rows are (engine/grasp_physics.h uses the same pair).
#pragma once

#include <graspsim/planner/quality.h>

#include <Eigen/Core>

#include <limits>
#include <string>
#include <vector>

namespace gs {

struct ContactForceOptions {
  // Coulomb friction coefficient (finite >= 0). Required: no default here, the caller's
  // friction is the pair's (one friction model, docs/physics.md)
  double mu = std::numeric_limits<double>::quiet_NaN();
  double torsional = 0.0;  // m, soft-finger coefficient (finite >= 0; 0: point contacts)
  int sides = 16;          // sides of the inscribed friction polygon, 4..256
  Eigen::Vector3d com = Eigen::Vector3d::Zero();  // torque reference point (the centre of mass)
};

// ok: the program was solved (value and forces valid). unbounded: the value has no finite
// maximum (a contact without a normal-force bound can balance any load). failed: the solver
// failed (message says why; also at its limits of 20000 iterations or 2 s, which a degenerate
// program can reach by cycling); value and forces must not be used.
enum class ContactForceStatus { kOk, kUnbounded, kFailed };
const char* to_string(ContactForceStatus s);

struct ContactForceResult {
  ContactForceStatus status = ContactForceStatus::kFailed;
  double value = 0.0;               // the program's optimum (see each function)
  std::vector<Eigen::Vector3d> f;   // N, force on the object at each contact
  std::vector<double> fn;           // N, its normal component
  std::vector<double> m;            // N m, moment about the contact normal
  std::string message;
};

// the largest squeeze: maximise sum_i fn_i / max_normal[i] over the contacts with a finite
// bound, subject to no net wrench on the object; a contact with max_normal = +inf (the palm,
// held by the arm) pushes whatever balances the others and counts nothing. value: that sum.
// max_normal.size() == contacts.size(), entries >= 0 (0: the contact pushes nothing) or +inf.
// Throws InputError for bad sizes, normals or options.
ContactForceResult internal_squeeze(const std::vector<Contact>& contacts, const std::vector<double>& max_normal,
                                    const ContactForceOptions& options);

// the breakaway load along a disturbance: the largest t >= 0 such that the contacts, with
// fn_i <= max_normal[i], balance the wrench t w (w = (force, torque about com), frame of the
// contacts; e.g. (d, 0) for a force along d in N, (0, a) for a torque about a in N m). value: t.
// w must be finite and non-zero.
ContactForceResult breakaway_load(const std::vector<Contact>& contacts, const std::vector<double>& max_normal,
                                  const Eigen::Matrix<double, 6, 1>& w, const ContactForceOptions& options);

}  // namespace gs
