// Contact-force linear programs (contact_forces.h) on GLPK's simplex: the variables, the cone
// rows and the wrench balance are built once per call by contact_program.
#include <graspsim/planner/contact_forces.h>

#include <graspsim/planner/error.h>
#include <graspsim/planner/format.h>

#include <Eigen/Geometry>
#include <glpk.h>

#include <cmath>
#include <array>
#include <memory>
#include <numbers>

namespace gs {

const char* to_string(ContactForceStatus s) {
  switch (s) {
    case ContactForceStatus::kOk: return "ok";
    case ContactForceStatus::kUnbounded: return "unbounded";
    case ContactForceStatus::kFailed: return "failed";
  }
  return "?";
}

namespace {

void check_inputs(const std::vector<Contact>& contacts, const std::vector<double>& max_normal,
                  const ContactForceOptions& o) {
  if (!(o.mu >= 0.0) || !std::isfinite(o.mu))
    throw InputError("contact forces: mu = " + format_number(o.mu) + " must be finite and >= 0");
  if (!(o.torsional >= 0.0) || !std::isfinite(o.torsional))
    throw InputError("contact forces: torsional = " + format_number(o.torsional) + " must be finite and >= 0");
  if (o.sides < 4 || o.sides > 256)
    throw InputError("contact forces: sides = " + std::to_string(o.sides) + " must be in 4..256");
  if (!o.com.allFinite()) throw InputError("contact forces: com is not finite");
  if (max_normal.size() != contacts.size())
    throw InputError("contact forces: " + std::to_string(max_normal.size()) + " normal-force bounds for " +
                     std::to_string(contacts.size()) + " contacts");
  for (size_t i = 0; i < contacts.size(); ++i) {
    const double len = contacts[i].n.norm();
    if (!contacts[i].p.allFinite() || !(len > 1e-9) || !std::isfinite(len))
      throw InputError("contact forces: contact " + std::to_string(i) + " has a non-finite point or a zero normal");
    if (!(max_normal[i] >= 0.0))
      throw InputError("contact forces: max_normal[" + std::to_string(i) + "] = " + format_number(max_normal[i]) +
                       " must be >= 0");
  }
}

struct GlpDeleter {
  void operator()(glp_prob* p) const { glp_delete_prob(p); }
};

// the program shared by both functions. columns per contact i (1-based, 4 i + 1..4): fn, ft1,
// ft2, m; column 4 n + 1: the load t (breakaway only). rows 1..6: the net wrench on the object
// (+ t w) = 0; then per contact the polygon rows (u_k . ft - mu cos(pi/sides) fn <= 0) and the
// two torsional rows (+-m - torsional fn <= 0)
class ContactProgram {
 public:
  ContactProgram(const std::vector<Contact>& contacts, const std::vector<double>& max_normal,
                 const ContactForceOptions& o, const Eigen::Matrix<double, 6, 1>* w)
      : contacts_(contacts), lp_(glp_create_prob()) {
    const int n = static_cast<int>(contacts.size());
    glp_set_obj_dir(lp_.get(), GLP_MAX);
    glp_add_cols(lp_.get(), 4 * n + (w ? 1 : 0));
    const double mu_in = o.mu * std::cos(std::numbers::pi / o.sides);
    const bool soft = o.torsional > 0.0;
    glp_add_rows(lp_.get(), 6 + n * (o.sides + (soft ? 2 : 0)));
    for (int r = 1; r <= 6; ++r) glp_set_row_bnds(lp_.get(), r, GLP_FX, 0.0, 0.0);
    int row = 6;
    basis_.resize(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d nrm = contacts[static_cast<size_t>(i)].n.normalized();
      const Eigen::Vector3d t1 = nrm.unitOrthogonal(), t2 = nrm.cross(t1);
      basis_[static_cast<size_t>(i)] = {nrm, t1, t2};
      const int c0 = 4 * i + 1;
      const double ub = max_normal[static_cast<size_t>(i)];
      glp_set_col_bnds(lp_.get(), c0, !std::isfinite(ub) ? GLP_LO : ub > 0.0 ? GLP_DB : GLP_FX, 0.0,
                       std::isfinite(ub) ? ub : 0.0);
      glp_set_col_bnds(lp_.get(), c0 + 1, GLP_FR, 0.0, 0.0);
      glp_set_col_bnds(lp_.get(), c0 + 2, GLP_FR, 0.0, 0.0);
      glp_set_col_bnds(lp_.get(), c0 + 3, soft ? GLP_FR : GLP_FX, 0.0, 0.0);
      // the net wrench: force rows 1..3, torque rows 4..6 (about com)
      const Eigen::Vector3d r = contacts[static_cast<size_t>(i)].p - o.com;
      const Eigen::Vector3d dirs[3] = {nrm, t1, t2};
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d tq = r.cross(dirs[k]);
        for (int a = 0; a < 3; ++a) {
          entry(1 + a, c0 + k, dirs[k][a]);
          entry(4 + a, c0 + k, tq[a]);
        }
      }
      for (int a = 0; a < 3; ++a) entry(4 + a, c0 + 3, nrm[a]);
      for (int k = 0; k < o.sides; ++k) {
        const double th = 2.0 * std::numbers::pi * k / o.sides;
        ++row;
        glp_set_row_bnds(lp_.get(), row, GLP_UP, 0.0, 0.0);
        entry(row, c0 + 1, std::cos(th));
        entry(row, c0 + 2, std::sin(th));
        entry(row, c0, -mu_in);
      }
      if (soft) {
        for (double s : {1.0, -1.0}) {
          ++row;
          glp_set_row_bnds(lp_.get(), row, GLP_UP, 0.0, 0.0);
          entry(row, c0 + 3, s);
          entry(row, c0, -o.torsional);
        }
      }
    }
    if (w) {
      load_col_ = 4 * n + 1;
      glp_set_col_bnds(lp_.get(), load_col_, GLP_LO, 0.0, 0.0);
      for (int a = 0; a < 6; ++a) entry(1 + a, load_col_, (*w)[a]);
    }
  }
  void objective(int col, double c) { glp_set_obj_coef(lp_.get(), col, c); }
  int load_col() const { return load_col_; }

  ContactForceResult solve() {
    glp_load_matrix(lp_.get(), static_cast<int>(ar_.size()) - 1, ia_.data(), ja_.data(), ar_.data());
    glp_term_out(GLP_OFF);
    glp_scale_prob(lp_.get(), GLP_SF_AUTO);
    glp_term_out(GLP_ON);
    glp_smcp parm;
    glp_init_smcp(&parm);
    parm.msg_lev = GLP_MSG_OFF;
    parm.presolve = GLP_OFF;
    // a degenerate program can make the simplex cycle: bounded work, then failed
    parm.it_lim = 20000;
    parm.tm_lim = 2000;  // ms
    ContactForceResult out;
    const int rc = glp_simplex(lp_.get(), &parm);
    const int st = glp_get_status(lp_.get());
    if (rc != 0 || (st != GLP_OPT && st != GLP_UNBND)) {
      out.status = ContactForceStatus::kFailed;
      out.message = "GLPK simplex: return code " + std::to_string(rc) + ", status " + std::to_string(st);
      return out;
    }
    if (st == GLP_UNBND) {
      out.status = ContactForceStatus::kUnbounded;
      out.value = std::numeric_limits<double>::infinity();
      return out;
    }
    out.status = ContactForceStatus::kOk;
    out.value = glp_get_obj_val(lp_.get());
    for (size_t i = 0; i < contacts_.size(); ++i) {
      const int c0 = 4 * static_cast<int>(i) + 1;
      const auto& [nrm, t1, t2] = basis_[i];
      const double fn = glp_get_col_prim(lp_.get(), c0);
      out.fn.push_back(fn);
      out.f.push_back(fn * nrm + glp_get_col_prim(lp_.get(), c0 + 1) * t1 + glp_get_col_prim(lp_.get(), c0 + 2) * t2);
      out.m.push_back(glp_get_col_prim(lp_.get(), c0 + 3));
    }
    return out;
  }

 private:
  void entry(int row, int col, double v) {
    if (std::abs(v) < 1e-12) return;  // the rounding of cos and sin at multiples of pi/2
    ia_.push_back(row);
    ja_.push_back(col);
    ar_.push_back(v);
  }
  const std::vector<Contact>& contacts_;
  std::unique_ptr<glp_prob, GlpDeleter> lp_;
  std::vector<std::array<Eigen::Vector3d, 3>> basis_;
  // GLPK's triplets are 1-based: element 0 unused
  std::vector<int> ia_{0}, ja_{0};
  std::vector<double> ar_{0.0};
  int load_col_ = 0;
};

}  // namespace

ContactForceResult internal_squeeze(const std::vector<Contact>& contacts, const std::vector<double>& max_normal,
                                    const ContactForceOptions& options) {
  check_inputs(contacts, max_normal, options);
  ContactProgram p(contacts, max_normal, options, nullptr);
  for (size_t i = 0; i < contacts.size(); ++i)
    if (std::isfinite(max_normal[i]) && max_normal[i] > 0.0) p.objective(4 * static_cast<int>(i) + 1, 1.0 / max_normal[i]);
  return p.solve();
}

ContactForceResult breakaway_load(const std::vector<Contact>& contacts, const std::vector<double>& max_normal,
                                  const Eigen::Matrix<double, 6, 1>& w, const ContactForceOptions& options) {
  check_inputs(contacts, max_normal, options);
  if (!w.allFinite() || !(w.norm() > 0.0)) throw InputError("breakaway load: the disturbance wrench must be finite and non-zero");
  ContactProgram p(contacts, max_normal, options, &w);
  p.objective(p.load_col(), 1.0);
  return p.solve();
}

}  // namespace gs
