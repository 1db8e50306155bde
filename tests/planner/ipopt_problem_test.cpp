// tests of planner/include/graspsim/planner/ipopt_problem.h
#include <graspsim/planner/error.h>
#include <graspsim/planner/ipopt_problem.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <utility>
#include <vector>

namespace gs {
namespace {

// minimise (x0 - 1)^2 + (x1 - 2)^2 subject to x0^2 + x1^2 <= r^2 (or = r^2), x in [-5, 5]^2.
// for r < sqrt(5) the solution is the point of the circle towards (1, 2).
class CircleProblem : public NlpProblem {
 public:
  CircleProblem(double r, bool equality, bool hessian, double x1_upper = 5.0)
      : r_(r), eq_(equality), hess_(hessian), x1_upper_(x1_upper) {}
  int num_variables() const override { return 2; }
  int num_constraints() const override { return 1; }
  void bounds(Eigen::Ref<Eigen::VectorXd> x_l, Eigen::Ref<Eigen::VectorXd> x_u,
              Eigen::Ref<Eigen::VectorXd> g_l, Eigen::Ref<Eigen::VectorXd> g_u) const override {
    x_l.setConstant(-5);
    x_u.setConstant(5);
    x_u[1] = x1_upper_;
    g_l[0] = eq_ ? r_ * r_ : -kNlpInfinity;
    g_u[0] = r_ * r_;
  }
  void set_point(const Eigen::Ref<const Eigen::VectorXd>& x) override {
    x_ = x;
    ++points;
  }
  double objective() override { return (x_ - Eigen::Vector2d(1, 2)).squaredNorm(); }
  void objective_gradient(Eigen::Ref<Eigen::VectorXd> g) override { g = 2 * (x_ - Eigen::Vector2d(1, 2)); }
  void constraints(Eigen::Ref<Eigen::VectorXd> g) override { g[0] = x_.squaredNorm(); }
  std::vector<std::pair<int, int>> jacobian_structure() const override { return {{0, 0}, {0, 1}}; }
  void jacobian_values(Eigen::Ref<Eigen::VectorXd> v) override { v = 2 * x_; }
  bool has_hessian() const override { return hess_; }
  std::vector<std::pair<int, int>> hessian_structure() const override { return {{0, 0}, {1, 1}}; }
  void hessian_values(double sigma, const Eigen::Ref<const Eigen::VectorXd>& lambda,
                      Eigen::Ref<Eigen::VectorXd> v) override {
    v.setConstant(2 * sigma + 2 * lambda[0]);
  }
  int points = 0;

 private:
  double r_;
  bool eq_, hess_;
  double x1_upper_;
  Eigen::Vector2d x_ = Eigen::Vector2d::Zero();
};

TEST(IpoptProblem, SolvesConstrainedProblemWithExactHessian) {
  CircleProblem p(1.0, false, true);
  const NlpResult r = solve_nlp(p, Eigen::Vector2d(0, 0));
  ASSERT_EQ(r.status, NlpStatus::kSolved) << nlp_status_name(r.status);
  const Eigen::Vector2d expect = Eigen::Vector2d(1, 2).normalized();
  EXPECT_NEAR((r.x - expect).norm(), 0.0, 1e-6);
  EXPECT_NEAR(r.g[0], 1.0, 1e-7);
  EXPECT_NEAR(r.objective, (expect - Eigen::Vector2d(1, 2)).squaredNorm(), 1e-6);
  EXPECT_GT(r.iterations, 0);
  EXPECT_GT(r.seconds, 0.0);
  EXPECT_GT(p.points, 0);
  // the multiplier of the active constraint: grad f + lambda grad g = 0
  EXPECT_NEAR(r.lambda[0], (std::sqrt(5.0) - 1.0), 1e-5);
}

TEST(IpoptProblem, QuasiNewtonWhenNoHessian) {
  CircleProblem p(1.0, true, false);
  const NlpResult r = solve_nlp(p, Eigen::Vector2d(0.5, 0.5));
  ASSERT_TRUE(nlp_status_converged(r.status)) << nlp_status_name(r.status);
  EXPECT_NEAR((r.x - Eigen::Vector2d(1, 2).normalized()).norm(), 0.0, 1e-5);
}

TEST(IpoptProblem, InfeasibleProblemIsReportedAsSuch) {
  // x0^2 + x1^2 = 100 cannot hold inside the box [-5, 5]^2 ... except at corners (50): no
  CircleProblem p(10.0, true, true);
  const NlpResult r = solve_nlp(p, Eigen::Vector2d(0.1, 0.1));
  EXPECT_EQ(r.status, NlpStatus::kInfeasible) << nlp_status_name(r.status);
  EXPECT_FALSE(nlp_status_converged(r.status));
  EXPECT_EQ(r.x.size(), 2);
}

TEST(IpoptProblem, IterationLimitIsAStatus) {
  CircleProblem p(1.0, true, true);
  NlpOptions o;
  o.max_iterations = 1;
  const NlpResult r = solve_nlp(p, Eigen::Vector2d(3, -3), o);
  EXPECT_EQ(r.status, NlpStatus::kMaxIterations) << nlp_status_name(r.status);
  EXPECT_EQ(r.iterations, 1);
}

// min sum_i c_i (x_i - t_i)^2 + x^T S x (indefinite for some c) subject to A x = b (equalities)
// and |x|^2 <= r^2 (inequality), x in [-2, 2]^n: a problem whose KKT systems are indefinite
// and need Ipopt's inertia correction
class RandomQcqp : public NlpProblem {
 public:
  RandomQcqp(int n, int m_eq, unsigned seed) : n_(n), m_(m_eq + 1) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> g;
    c_.resize(n);
    t_.resize(n);
    for (int i = 0; i < n; ++i) {
      c_[i] = i % 4 == 3 ? -0.3 : 1.0 + std::abs(g(rng));
      t_[i] = g(rng);
    }
    S_ = Eigen::MatrixXd::Zero(n, n);
    for (int i = 0; i + 1 < n; ++i) S_(i, i + 1) = S_(i + 1, i) = 0.2 * g(rng);
    A_.resize(m_eq, n);
    for (int i = 0; i < m_eq; ++i)
      for (int j = 0; j < n; ++j) A_(i, j) = g(rng);
    b_ = A_ * (0.1 * t_);
  }
  int num_variables() const override { return n_; }
  int num_constraints() const override { return m_; }
  void bounds(Eigen::Ref<Eigen::VectorXd> x_l, Eigen::Ref<Eigen::VectorXd> x_u,
              Eigen::Ref<Eigen::VectorXd> g_l, Eigen::Ref<Eigen::VectorXd> g_u) const override {
    x_l.setConstant(-2);
    x_u.setConstant(2);
    g_l.head(m_ - 1) = b_;
    g_u.head(m_ - 1) = b_;
    g_l[m_ - 1] = -kNlpInfinity;
    g_u[m_ - 1] = 0.5 * n_;
  }
  void set_point(const Eigen::Ref<const Eigen::VectorXd>& x) override { x_ = x; }
  double objective() override {
    return (c_.array() * (x_ - t_).array().square()).sum() + x_.dot(S_ * x_);
  }
  void objective_gradient(Eigen::Ref<Eigen::VectorXd> g) override {
    g = 2.0 * (c_.array() * (x_ - t_).array()).matrix() + 2.0 * S_ * x_;
  }
  void constraints(Eigen::Ref<Eigen::VectorXd> g) override {
    g.head(m_ - 1) = A_ * x_;
    g[m_ - 1] = x_.squaredNorm();
  }
  std::vector<std::pair<int, int>> jacobian_structure() const override {
    std::vector<std::pair<int, int>> s;
    for (int i = 0; i < m_; ++i)
      for (int j = 0; j < n_; ++j) s.emplace_back(i, j);
    return s;
  }
  void jacobian_values(Eigen::Ref<Eigen::VectorXd> v) override {
    int k = 0;
    for (int i = 0; i < m_ - 1; ++i)
      for (int j = 0; j < n_; ++j) v[k++] = A_(i, j);
    for (int j = 0; j < n_; ++j) v[k++] = 2.0 * x_[j];
  }
  bool has_hessian() const override { return true; }
  std::vector<std::pair<int, int>> hessian_structure() const override {
    std::vector<std::pair<int, int>> s;
    for (int i = 0; i < n_; ++i) {
      s.emplace_back(i, i);
      if (i > 0) s.emplace_back(i, i - 1);
    }
    return s;
  }
  void hessian_values(double sigma, const Eigen::Ref<const Eigen::VectorXd>& lambda,
                      Eigen::Ref<Eigen::VectorXd> v) override {
    int k = 0;
    for (int i = 0; i < n_; ++i) {
      v[k++] = sigma * (2.0 * c_[i]) + 2.0 * lambda[m_ - 1];
      if (i > 0) v[k++] = sigma * 2.0 * S_(i, i - 1);
    }
  }

 private:
  int n_, m_;
  Eigen::VectorXd c_, t_, b_, x_;
  Eigen::MatrixXd S_, A_;
};

TEST(IpoptProblem, DenseKktSolverTakesTheSameStepsAsMumps) {
  // the same problems with the dense LDL^T (Ipopt's "ma27" slot) and with MUMPS: the same
  // status and optimum (the steps agree up to rounding)
  int compared = 0;
  for (auto [n, m] : std::vector<std::pair<int, int>>{{3, 1}, {8, 3}, {25, 6}, {40, 10}}) {
    for (unsigned seed = 1; seed <= 3; ++seed) {
      RandomQcqp p(n, m, seed);
      const Eigen::VectorXd x0 = Eigen::VectorXd::Constant(n, 0.1);
      NlpOptions dense, mumps;
      mumps.dense_kkt = false;
      const NlpResult rd = solve_nlp(p, x0, dense);
      const NlpResult rm = solve_nlp(p, x0, mumps);
      EXPECT_EQ(rd.status, rm.status) << n << " " << m << " " << seed << ": "
                                      << nlp_status_name(rd.status) << " vs " << nlp_status_name(rm.status);
      if (!nlp_status_converged(rm.status)) continue;
      ++compared;
      EXPECT_LE((rd.x - rm.x).norm(), 1e-6 * (1.0 + rm.x.norm())) << n << " " << m << " " << seed;
      EXPECT_NEAR(rd.objective, rm.objective, 1e-8 * (1.0 + std::abs(rm.objective)));
      EXPECT_NEAR(rd.iterations, rm.iterations, 2) << n << " " << m << " " << seed;
    }
  }
  EXPECT_GE(compared, 9);
}

TEST(IpoptProblem, BadStartPointThrows) {
  CircleProblem p(1.0, true, true);
  EXPECT_THROW(solve_nlp(p, Eigen::Vector3d(0, 0, 0)), InputError);
  EXPECT_THROW(solve_nlp(p, Eigen::Vector2d(NAN, 0)), InputError);
}

TEST(IpoptProblem, StatusNames) {
  EXPECT_STREQ(nlp_status_name(NlpStatus::kSolved), "solved");
  EXPECT_STREQ(nlp_status_name(NlpStatus::kInfeasible), "infeasible");
  EXPECT_STREQ(nlp_status_name(NlpStatus::kMaxIterations), "max_iterations");
}

// the dense local solver and the KKT certificate

TEST(IpoptLocalSolver, CertifiesTheEqualityConstrainedOptimum) {
  CircleProblem p(1.0, true, true);
  const NlpResult r = solve_nlp_local(p, Eigen::Vector2d(0.5, -0.5));
  ASSERT_EQ(r.status, NlpStatus::kSolved) << nlp_status_name(r.status);
  EXPECT_NEAR((r.x - Eigen::Vector2d(1, 2).normalized()).norm(), 0.0, 1e-9);
  EXPECT_NEAR(r.lambda[0], std::sqrt(5.0) - 1.0, 1e-8);
  EXPECT_GT(r.iterations, 0);
  const KktReport k = check_kkt(p, r.x);
  EXPECT_TRUE(k.certified) << k.reason;
  EXPECT_LE(k.constraint_violation, 1e-8);
}

TEST(IpoptLocalSolver, HoldsAnActiveBoundWithTheRightMultiplierSign) {
  // x1 <= 0.3 cuts the circle below the unconstrained optimum: x = (sqrt(1 - 0.09), 0.3)
  CircleProblem p(1.0, true, true, 0.3);
  const NlpResult r = solve_nlp_local(p, Eigen::Vector2d(0.5, 0.1));
  ASSERT_EQ(r.status, NlpStatus::kSolved) << nlp_status_name(r.status);
  EXPECT_NEAR(r.x[0], std::sqrt(1.0 - 0.09), 1e-9);
  EXPECT_DOUBLE_EQ(r.x[1], 0.3);
  const KktReport k = check_kkt(p, r.x);
  ASSERT_TRUE(k.certified) << k.reason;
  EXPECT_LT(k.z[1], 0.0);  // upper bound active: z = z_L - z_U < 0
  // Ipopt agrees
  const NlpResult ri = solve_nlp(p, Eigen::Vector2d(0.5, 0.1));
  ASSERT_EQ(ri.status, NlpStatus::kSolved);
  EXPECT_NEAR((ri.x - r.x).norm(), 0.0, 1e-6);
}

TEST(IpoptLocalSolver, CertificateRejectsMaximaAndInfeasiblePoints) {
  CircleProblem p(1.0, true, true);
  // the far point of the circle is stationary but a maximum on it
  const KktReport kmax = check_kkt(p, -Eigen::Vector2d(1, 2).normalized());
  EXPECT_FALSE(kmax.certified);
  EXPECT_LT(kmax.min_curvature, 0.0);
  EXPECT_LE(kmax.stationarity, 1e-9);
  // off the circle
  const KktReport koff = check_kkt(p, 1.01 * Eigen::Vector2d(1, 2).normalized());
  EXPECT_FALSE(koff.certified);
  EXPECT_NEAR(koff.constraint_violation, 1.01 * 1.01 - 1.0, 1e-12);
  // a feasible non-stationary point
  const KktReport kns = check_kkt(p, Eigen::Vector2d(1, 0));
  EXPECT_FALSE(kns.certified);
  EXPECT_GT(kns.stationarity, 0.1);
}

TEST(IpoptLocalSolver, NeverReportsSolvedWhenItCannotCertify) {
  // infeasible: x0^2 + x1^2 = 100 outside the box
  CircleProblem far(10.0, true, true);
  const NlpResult r1 = solve_nlp_local(far, Eigen::Vector2d(0.1, 0.1));
  EXPECT_EQ(r1.status, NlpStatus::kInfeasible) << nlp_status_name(r1.status);
  // an active inequality row is outside what the local solver certifies: the caller uses Ipopt
  CircleProblem ineq(1.0, false, true);
  const NlpResult r2 = solve_nlp_local(ineq, Eigen::Vector2d(0.0, 0.0));
  EXPECT_NE(r2.status, NlpStatus::kSolved) << nlp_status_name(r2.status);
  // without an exact Hessian nothing is certified
  CircleProblem nohess(1.0, true, false);
  EXPECT_NE(solve_nlp_local(nohess, Eigen::Vector2d(0.5, 0.5)).status, NlpStatus::kSolved);
  EXPECT_THROW(solve_nlp_local(far, Eigen::Vector3d(0, 0, 0)), InputError);
}

}  // namespace
}  // namespace gs
