// The one place where Ipopt's TNLP interface is implemented: an adapter from gs::NlpProblem.
#include <graspsim/planner/error.h>
#include <graspsim/planner/ipopt_problem.h>

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>

#include <chrono>
#include <mutex>

namespace gs {
namespace {

using Ipopt::Index;
using Ipopt::Number;

// adapts an NlpProblem to Ipopt's TNLP and records the final iterate
class TnlpAdapter : public Ipopt::TNLP {
 public:
  TnlpAdapter(NlpProblem* problem, const Eigen::VectorXd& x0)
      : p_(problem), n_(problem->num_variables()), m_(problem->num_constraints()), x0_(x0) {
    jac_ = p_->jacobian_structure();
    if (p_->has_hessian()) hess_ = p_->hessian_structure();
    for (const auto& [r, c] : jac_) GS_CHECK(r >= 0 && r < m_ && c >= 0 && c < n_);
    for (const auto& [r, c] : hess_) GS_CHECK(r >= c && c >= 0 && r < n_);
    result.x = x0;
    result.g = Eigen::VectorXd::Zero(m_);
    result.lambda = Eigen::VectorXd::Zero(m_);
  }

  NlpResult result;
  bool finalized = false;

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = n_;
    m = m_;
    nnz_jac_g = static_cast<Index>(jac_.size());
    nnz_h_lag = static_cast<Index>(hess_.size());
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    p_->bounds(Eigen::Map<Eigen::VectorXd>(x_l, n), Eigen::Map<Eigen::VectorXd>(x_u, n),
               Eigen::Map<Eigen::VectorXd>(g_l, m), Eigen::Map<Eigen::VectorXd>(g_u, m));
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number*, Number*, Index,
                          bool init_lambda, Number*) override {
    // only primal starts are supported (no warm start of multipliers)
    if (!init_x || init_z || init_lambda) return false;
    Eigen::Map<Eigen::VectorXd>(x, n) = x0_;
    return true;
  }

  bool eval_f(Index n, const Number* x, bool new_x, Number& obj_value) override {
    update(n, x, new_x);
    obj_value = p_->objective();
    return std::isfinite(obj_value);
  }

  bool eval_grad_f(Index n, const Number* x, bool new_x, Number* grad_f) override {
    update(n, x, new_x);
    p_->objective_gradient(Eigen::Map<Eigen::VectorXd>(grad_f, n));
    return true;
  }

  bool eval_g(Index n, const Number* x, bool new_x, Index m, Number* g) override {
    update(n, x, new_x);
    if (m > 0) p_->constraints(Eigen::Map<Eigen::VectorXd>(g, m));
    return true;
  }

  bool eval_jac_g(Index n, const Number* x, bool new_x, Index, Index nele_jac, Index* iRow,
                  Index* jCol, Number* values) override {
    if (values == nullptr) {
      for (Index k = 0; k < nele_jac; ++k) {
        iRow[k] = jac_[k].first;
        jCol[k] = jac_[k].second;
      }
      return true;
    }
    update(n, x, new_x);
    if (nele_jac > 0) p_->jacobian_values(Eigen::Map<Eigen::VectorXd>(values, nele_jac));
    return true;
  }

  bool eval_h(Index n, const Number* x, bool new_x, Number obj_factor, Index m,
              const Number* lambda, bool, Index nele_hess, Index* iRow, Index* jCol,
              Number* values) override {
    if (values == nullptr) {
      for (Index k = 0; k < nele_hess; ++k) {
        iRow[k] = hess_[k].first;
        jCol[k] = hess_[k].second;
      }
      return true;
    }
    update(n, x, new_x);
    const Eigen::VectorXd lam =
        m > 0 ? Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(lambda, m)) : Eigen::VectorXd();
    p_->hessian_values(obj_factor, lam, Eigen::Map<Eigen::VectorXd>(values, nele_hess));
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number*,
                         const Number*, Index m, const Number* g, const Number* lambda,
                         Number obj_value, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    finalized = true;
    result.x = Eigen::Map<const Eigen::VectorXd>(x, n);
    if (m > 0) {
      result.g = Eigen::Map<const Eigen::VectorXd>(g, m);
      result.lambda = Eigen::Map<const Eigen::VectorXd>(lambda, m);
    }
    result.objective = obj_value;
  }

 private:
  void update(Index n, const Number* x, bool new_x) {
    if (new_x || !have_x_) {
      p_->set_point(Eigen::Map<const Eigen::VectorXd>(x, n));
      have_x_ = true;
    }
  }

  NlpProblem* p_;
  int n_, m_;
  Eigen::VectorXd x0_;
  std::vector<std::pair<int, int>> jac_, hess_;
  bool have_x_ = false;
};

NlpStatus map_status(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return NlpStatus::kSolved;
    case Ipopt::Solved_To_Acceptable_Level: return NlpStatus::kSolvedAcceptable;
    case Ipopt::Infeasible_Problem_Detected: return NlpStatus::kInfeasible;
    case Ipopt::Search_Direction_Becomes_Too_Small: return NlpStatus::kSearchDirectionTooSmall;
    case Ipopt::Diverging_Iterates: return NlpStatus::kDiverging;
    case Ipopt::Maximum_Iterations_Exceeded: return NlpStatus::kMaxIterations;
    case Ipopt::Maximum_CpuTime_Exceeded: return NlpStatus::kMaxTime;
    case Ipopt::Restoration_Failed: return NlpStatus::kRestorationFailed;
    case Ipopt::Error_In_Step_Computation: return NlpStatus::kStepFailed;
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return NlpStatus::kNotEnoughFreedom;
    case Ipopt::Invalid_Problem_Definition:
    case Ipopt::Invalid_Option: return NlpStatus::kInvalidProblem;
    case Ipopt::Invalid_Number_Detected: return NlpStatus::kInvalidNumber;
    default: return NlpStatus::kInternalError;
  }
}

// MUMPS (the only linear solver here) is not thread-safe (REFERENCE.md s5)
std::mutex& ipopt_mutex() {
  static std::mutex m;
  return m;
}

}  // namespace

const char* nlp_status_name(NlpStatus s) {
  switch (s) {
    case NlpStatus::kSolved: return "solved";
    case NlpStatus::kSolvedAcceptable: return "acceptable";
    case NlpStatus::kInfeasible: return "infeasible";
    case NlpStatus::kSearchDirectionTooSmall: return "search_direction_too_small";
    case NlpStatus::kDiverging: return "diverging";
    case NlpStatus::kMaxIterations: return "max_iterations";
    case NlpStatus::kMaxTime: return "max_time";
    case NlpStatus::kRestorationFailed: return "restoration_failed";
    case NlpStatus::kStepFailed: return "step_failed";
    case NlpStatus::kNotEnoughFreedom: return "not_enough_freedom";
    case NlpStatus::kInvalidProblem: return "invalid_problem";
    case NlpStatus::kInvalidNumber: return "invalid_number";
    case NlpStatus::kInternalError: return "internal_error";
  }
  return "internal_error";
}

bool nlp_status_converged(NlpStatus s) {
  return s == NlpStatus::kSolved || s == NlpStatus::kSolvedAcceptable;
}

NlpResult solve_nlp(NlpProblem& problem, const Eigen::VectorXd& x0, const NlpOptions& options) {
  const int n = problem.num_variables();
  if (x0.size() != n)
    throw InputError("solve_nlp: start point has " + std::to_string(x0.size()) +
                     " entries, the problem has " + std::to_string(n) + " variables");
  if (!x0.allFinite()) throw InputError("solve_nlp: start point is not finite");

  std::lock_guard<std::mutex> lock(ipopt_mutex());
  // one application for the process: creating and initialising one costs milliseconds, more
  // than a small solve. every option is set again before each solve.
  static Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
  static Ipopt::ApplicationReturnStatus init_status = Ipopt::Solve_Succeeded;
  if (!Ipopt::IsValid(app)) {
    app = IpoptApplicationFactory();
    app->Options()->SetStringValue("sb", "yes");
    app->Options()->SetIntegerValue("print_level", 0);
    // Initialize("") reads no options file (an ipopt.opt in the working directory is ignored)
    init_status = app->Initialize("");
  }
  Ipopt::SmartPtr<TnlpAdapter> tnlp = new TnlpAdapter(&problem, x0);
  Ipopt::SmartPtr<Ipopt::OptionsList> o = app->Options();
  o->SetStringValue("sb", "yes");
  o->SetIntegerValue("print_level", options.print_level);
  o->SetStringValue("linear_solver", "mumps");
  o->SetIntegerValue("max_iter", options.max_iterations);
  o->SetNumericValue("tol", options.tolerance);
  o->SetNumericValue("constr_viol_tol", options.constraint_tolerance);
  o->SetNumericValue("acceptable_tol", options.acceptable_tolerance);
  o->SetNumericValue("max_cpu_time", options.max_seconds);
  o->SetStringValue("hessian_approximation", problem.has_hessian() ? "exact" : "limited-memory");
  o->SetStringValue("mu_strategy", options.adaptive_mu ? "adaptive" : "monotone");
  o->SetStringValue("derivative_test", !options.check_derivatives ? "none"
                                       : problem.has_hessian() ? "second-order" : "first-order");
  o->SetNumericValue("derivative_test_perturbation", 1e-7);

  const auto t0 = std::chrono::steady_clock::now();
  NlpResult out;
  Ipopt::ApplicationReturnStatus st = init_status;
  if (st == Ipopt::Solve_Succeeded) st = app->OptimizeTNLP(tnlp);
  const auto t1 = std::chrono::steady_clock::now();

  out = tnlp->result;
  out.status = map_status(st);
  out.seconds = std::chrono::duration<double>(t1 - t0).count();
  if (Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app->Statistics(); Ipopt::IsValid(stats))
    out.iterations = stats->IterationCount();
  if (!tnlp->finalized) {
    // Ipopt stopped before iterating: report the start point as it is
    out.x = x0;
  }
  return out;
}

}  // namespace gs
