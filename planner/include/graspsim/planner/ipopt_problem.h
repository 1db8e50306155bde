// A small generic interface to Ipopt (REFERENCE.md s5): a problem describes its sizes, bounds,
// objective, constraints and their derivatives; solve_nlp() runs Ipopt on it and returns an
// explicit status. Ipopt itself stays out of this header (it is a private dependency of the
// planner library).
//
//   minimise f(x)  subject to  x_l <= x <= x_u,  g_l <= g(x) <= g_u
//
// Bounds of +-kNlpInfinity mean "none"; g_l == g_u is an equality. Derivatives are analytic
// and given in fixed sparsity structures (triplets), the Hessian of the Lagrangian
// sigma * grad^2 f + sum_i lambda_i grad^2 g_i as its lower triangle (row >= col).
//
// Thread safety: MUMPS in this Ipopt build is not thread-safe, so solve_nlp() holds a process-wide
// mutex: solves from several threads run one after the other, never at once.
#pragma once

#include <Eigen/Core>

#include <string>
#include <utility>
#include <vector>

namespace gs {

inline constexpr double kNlpInfinity = 1e20;  // Ipopt's default nlp_upper_bound_inf

// the outcome of one Ipopt run, mapped one-to-one from Ipopt's ApplicationReturnStatus
enum class NlpStatus {
  kSolved,                   // Solve_Succeeded: converged to tolerance
  kSolvedAcceptable,         // Solved_To_Acceptable_Level
  kInfeasible,               // Infeasible_Problem_Detected (locally infeasible)
  kSearchDirectionTooSmall,  // Search_Direction_Becomes_Too_Small
  kDiverging,                // Diverging_Iterates
  kMaxIterations,            // Maximum_Iterations_Exceeded
  kMaxTime,                  // Maximum_CpuTime_Exceeded
  kRestorationFailed,        // Restoration_Failed
  kStepFailed,               // Error_In_Step_Computation
  kNotEnoughFreedom,         // Not_Enough_Degrees_Of_Freedom (more equalities than variables)
  kInvalidProblem,           // Invalid_Problem_Definition / Invalid_Option
  kInvalidNumber,            // Invalid_Number_Detected (NaN or inf from a callback)
  kInternalError,            // any other Ipopt failure (exceptions, memory, internal error)
};

// "solved", "acceptable", "infeasible", ...
const char* nlp_status_name(NlpStatus s);
// true for kSolved and kSolvedAcceptable
bool nlp_status_converged(NlpStatus s);

// a problem for Ipopt. Sizes and structures must not change during a solve. set_point() is
// called whenever x changes, before the evaluations at that x, so evaluations may reuse work
// (forward kinematics) cached by set_point().
class NlpProblem {
 public:
  virtual ~NlpProblem() = default;

  virtual int num_variables() const = 0;
  virtual int num_constraints() const = 0;
  // x_l, x_u have num_variables(), g_l, g_u num_constraints() entries (already sized)
  virtual void bounds(Eigen::Ref<Eigen::VectorXd> x_l, Eigen::Ref<Eigen::VectorXd> x_u,
                      Eigen::Ref<Eigen::VectorXd> g_l, Eigen::Ref<Eigen::VectorXd> g_u) const = 0;

  virtual void set_point(const Eigen::Ref<const Eigen::VectorXd>& x) = 0;
  virtual double objective() = 0;
  virtual void objective_gradient(Eigen::Ref<Eigen::VectorXd> grad) = 0;
  virtual void constraints(Eigen::Ref<Eigen::VectorXd> g) = 0;

  // constraint Jacobian: (row, col) pairs, then the values in the same order
  virtual std::vector<std::pair<int, int>> jacobian_structure() const = 0;
  virtual void jacobian_values(Eigen::Ref<Eigen::VectorXd> values) = 0;

  // exact Hessian of the Lagrangian; when has_hessian() is false Ipopt uses its limited-memory
  // quasi-Newton approximation instead and the two functions below are never called
  virtual bool has_hessian() const { return false; }
  // lower triangle (row >= col), no duplicates required (duplicates are summed by Ipopt)
  virtual std::vector<std::pair<int, int>> hessian_structure() const { return {}; }
  virtual void hessian_values(double /*sigma*/, const Eigen::Ref<const Eigen::VectorXd>& /*lambda*/,
                              Eigen::Ref<Eigen::VectorXd> /*values*/) {}
};

struct NlpOptions {
  int max_iterations = 200;              // Ipopt max_iter
  double tolerance = 1e-8;               // Ipopt tol (scaled KKT error)
  double constraint_tolerance = 1e-8;    // Ipopt constr_viol_tol (absolute, in g's units)
  double acceptable_tolerance = 1e-6;    // Ipopt acceptable_tol
  double max_seconds = 10.0;             // Ipopt max_cpu_time
  bool check_derivatives = false;        // Ipopt's second-order derivative checker (prints)
  int print_level = 0;                   // 0 = silent (5 = Ipopt's normal output)
  bool adaptive_mu = false;              // Ipopt mu_strategy adaptive (default monotone)
};

struct NlpResult {
  NlpStatus status = NlpStatus::kInternalError;
  Eigen::VectorXd x;          // final iterate (the start point when Ipopt did not start)
  Eigen::VectorXd g;          // constraints at x
  Eigen::VectorXd lambda;     // constraint multipliers at x
  double objective = 0.0;
  int iterations = 0;
  double seconds = 0.0;       // wall-clock time of the solve
};

// runs Ipopt from x0 (num_variables() entries; clipped into the bounds by Ipopt) with MUMPS.
// never throws for solver failures (they are statuses); throws InputError when x0 has the
// wrong size or is not finite.
NlpResult solve_nlp(NlpProblem& problem, const Eigen::VectorXd& x0, const NlpOptions& options = {});

}  // namespace gs
