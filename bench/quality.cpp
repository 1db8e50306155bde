// Benchmark of the exact grasp quality solver against the qhull reference (issue 3):
//  1. speed: contacts 10/20/50/100 on a 30 mm sphere, mu = 0.5, m = 8; median ms per grasp
//     of the exact solver and of the qhull reference on the same grasps, and their ratio;
//  2. exactness sweep: >= 10,000 random and adversarial grasps (coplanar, collinear,
//     duplicated contacts, two antipodal contacts, one contact, mu = 0, planar mode, sizes
//     1e-4..1e3 m), max relative difference against qhull and failure count.
// Usage: bench_quality [--quick] [--sweep N] [--speed-only] [--sweep-only] [--seed S]
#include <graspsim/planner/quality.h>
#include <graspsim/planner/quality_qhull.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <vector>

namespace {

using Eigen::Vector3d;
using gs::Contact;
using gs::QualityOptions;
using gs::QualityResult;
using gs::QualityStatus;

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

Vector3d unit(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  Vector3d d(g(rng), g(rng), g(rng));
  return d.normalized();
}

// contacts on a sphere of radius r, normals pointing at the centre (tilted by `tilt`)
std::vector<Contact> sphere_grasp(int n, double r, std::mt19937_64& rng, double tilt) {
  std::vector<Contact> cs;
  for (int i = 0; i < n; ++i) {
    const Vector3d d = unit(rng);
    cs.push_back({r * d, (-d + tilt * unit(rng)).normalized()});
  }
  return cs;
}

double rel(double a, double b) {
  const double m = std::max(std::abs(a), std::abs(b));
  return m > 0 ? std::abs(a - b) / m : 0.0;
}

struct Args {
  bool quick = false, speed = true, sweep = true;
  int sweep_n = 10000;
  unsigned long seed = 1;
};

void speed_table(const Args& a) {
  std::printf("speed: contacts on a 30 mm sphere, normals to the centre, mu = 0.5, m = 8\n");
  std::printf("%8s %7s %12s %7s %12s %12s %8s %10s %8s %9s\n", "contacts", "grasps", "exact_ms",
              "qhull_n", "exact_ms(q)", "qhull_ms", "ratio", "max_rel", "facets", "us/facet");
  std::mt19937_64 rng(a.seed);
  double ms20 = 0, ratio20 = 0, ms100 = 0;
  for (int nc : {10, 20, 50, 100}) {
    const int n_exact = a.quick ? 11 : (nc <= 20 ? 101 : 31);
    const int n_qhull = a.quick ? (nc <= 20 ? 5 : (nc == 50 ? 2 : 1)) : (nc <= 20 ? 21 : (nc == 50 ? 7 : 3));
    QualityOptions o;
    o.mu = 0.5;
    o.edges = 8;
    std::vector<double> te, teq, tq, nf, tf;
    double max_rel = 0.0;
    for (int g = 0; g < n_exact; ++g) {
      const auto cs = sphere_grasp(nc, 0.03, rng, 0.0);
      const QualityResult r = gs::grasp_quality(cs, o);
      te.push_back(r.time_ms);
      // the expanding polytope's facets: the solver's cost is proportional to them
      nf.push_back(r.facets_created);
      if (r.facets_created > 0) tf.push_back(1e3 * r.time_ms / r.facets_created);
      if (g < n_qhull) {
        teq.push_back(r.time_ms);
        const QualityResult q = gs::grasp_quality_qhull(cs, o);
        tq.push_back(q.time_ms);
        max_rel = std::max(max_rel, rel(r.signed_distance, q.signed_distance));
        if (r.status != q.status || r.force_closure != q.force_closure)
          max_rel = std::max(max_rel, 1.0);
      }
    }
    const double me = median(te), meq = median(teq), mq = median(tq);
    std::printf("%8d %7d %12.4f %7d %12.4f %12.2f %8.1f %10.2e %8.0f %9.3f\n", nc, n_exact, me,
                n_qhull, meq, mq, mq / meq, max_rel, median(nf), median(tf));
    if (nc == 20) {
      ms20 = me;
      ratio20 = mq / meq;
    }
    if (nc == 100) ms100 = me;
  }
  std::printf("target 20 contacts <= 1 ms: %.3f ms %s\n", ms20, ms20 <= 1.0 ? "MET" : "NOT MET");
  std::printf("target 20 contacts >= 50x the qhull reference: %.1fx %s\n", ratio20,
              ratio20 >= 50 ? "MET" : "NOT MET");
  std::printf("target 100 contacts <= 10 ms: %.3f ms %s\n", ms100,
              ms100 <= 10.0 ? "MET" : "NOT MET");
}

// one grasp of the sweep: family k, returns the contacts and options
struct Case {
  std::vector<Contact> contacts;
  QualityOptions options;
  const char* family;
};

Case make_case(int k, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const double size = std::pow(10.0, -4.0 + 7.0 * U(rng));  // 1e-4 .. 1e3 m
  Case c;
  c.options.mu = (k % 13 == 0) ? 0.0 : 0.05 + 1.2 * U(rng);
  c.options.edges = (k % 4 == 0) ? 4 : ((k % 4 == 1) ? 6 : 8);
  const int fam = k % 9;
  const int n = 2 + static_cast<int>(U(rng) * 9);  // 2..10 contacts
  switch (fam) {
    case 0:
    case 1:
      c.family = "random";
      c.contacts = sphere_grasp(n + (k % 17 == 0 ? 8 : 0), size, rng, 0.6);
      break;
    case 2: {
      c.family = "coplanar";
      c.contacts = sphere_grasp(n + 1, size, rng, 0.6);
      for (auto& ct : c.contacts) ct.p.z() = 0.0;  // contact points in the plane z = 0
      break;
    }
    case 3: {
      c.family = "collinear";
      const Vector3d axis = unit(rng);
      for (int i = 0; i < n + 1; ++i) {
        Vector3d nrm = unit(rng);
        nrm -= nrm.dot(axis) * axis;  // normals perpendicular to the line
        if (nrm.norm() < 1e-3) nrm = axis.unitOrthogonal();
        c.contacts.push_back({size * (2 * U(rng) - 1) * axis, nrm.normalized()});
      }
      break;
    }
    case 4: {
      c.family = "duplicated";
      c.contacts = sphere_grasp(n, size, rng, 0.6);
      const auto copy = c.contacts;
      for (int i = 0; i < n; i += 2) c.contacts.push_back(copy[i]);
      break;
    }
    case 5: {
      c.family = "antipodal";
      const Vector3d d = unit(rng);
      c.contacts = {{size * d, -d}, {-size * d, d}};
      break;
    }
    case 6: {
      c.family = "one contact";
      c.contacts = sphere_grasp(1, size, rng, 0.6);
      break;
    }
    case 7: {
      c.family = "mu=0";
      c.options.mu = 0.0;
      c.contacts = sphere_grasp(n + 4, size, rng, 0.6);
      break;
    }
    default: {
      c.family = "planar";
      c.options.planar = true;
      for (int i = 0; i < n; ++i) {
        const double t = 2 * M_PI * U(rng), s = 2 * M_PI * U(rng);
        const Vector3d d(std::cos(t), std::sin(t), 0);
        Vector3d nrm = -d + 0.6 * Vector3d(std::cos(s), std::sin(s), 0);
        if (nrm.norm() < 1e-3) nrm = -d;
        c.contacts.push_back({size * d, nrm.normalized()});
      }
      break;
    }
  }
  // a com offset and a given torque scale in some grasps
  if (k % 5 == 0) c.options.com = size * 0.3 * unit(rng);
  if (k % 7 == 0) c.options.torque_scale = size * (0.5 + U(rng));
  return c;
}

void sweep(const Args& a) {
  const int N = a.sweep_n;
  std::printf("\nexactness sweep: %d grasps, exact solver vs qhull reference\n", N);
  std::mt19937_64 rng(a.seed + 1000);
  int failures = 0, status_mismatch = 0, fc_mismatch = 0, n_fc = 0, n_deg = 0, n_out = 0;
  double max_rel_sd = 0.0, max_rel_eps = 0.0;
  const char* worst_family = "-";
  struct Fam {
    const char* name;
    int n = 0;
    double max_rel = 0.0;
  };
  std::vector<Fam> fams;
  auto fam_of = [&](const char* name) -> Fam& {
    for (auto& f : fams)
      if (std::strcmp(f.name, name) == 0) return f;
    fams.push_back({name});
    return fams.back();
  };
  double t_exact = 0.0, t_qhull = 0.0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < N; ++k) {
    const Case c = make_case(k, rng);
    const QualityResult r = gs::grasp_quality(c.contacts, c.options);
    const QualityResult q = gs::grasp_quality_qhull(c.contacts, c.options);
    t_exact += r.time_ms;
    t_qhull += q.time_ms;
    Fam& f = fam_of(c.family);
    ++f.n;
    if (r.status == QualityStatus::kFailed || q.status == QualityStatus::kFailed) {
      ++failures;
      std::printf("  FAILED grasp %d (%s): exact '%s' qhull '%s'\n", k, c.family,
                  r.message.c_str(), q.message.c_str());
      continue;
    }
    if (r.status != q.status) ++status_mismatch;
    if (r.force_closure != q.force_closure) ++fc_mismatch;
    n_fc += r.force_closure;
    n_deg += r.status == QualityStatus::kDegenerate;
    n_out += r.signed_distance < 0;
    const double d = rel(r.signed_distance, q.signed_distance);
    if (d > max_rel_sd) {
      max_rel_sd = d;
      worst_family = c.family;
    }
    f.max_rel = std::max(f.max_rel, d);
    if (r.force_closure) max_rel_eps = std::max(max_rel_eps, rel(r.epsilon, q.epsilon));
    if (d > 1e-9)
      std::printf("  grasp %d (%s): exact %.17g qhull %.17g rel %.2e\n", k, c.family,
                  r.signed_distance, q.signed_distance, d);
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("%-12s %7s %12s\n", "family", "grasps", "max_rel_sd");
  for (const auto& f : fams) std::printf("%-12s %7d %12.2e\n", f.name, f.n, f.max_rel);
  std::printf("grasps %d: force closure %d, degenerate %d, origin outside %d\n", N, n_fc,
              n_deg, n_out);
  std::printf("failures %d, status mismatches %d, force-closure mismatches %d\n", failures,
              status_mismatch, fc_mismatch);
  std::printf("max relative difference: epsilon %.2e, signed distance %.2e (worst: %s)\n",
              max_rel_eps, max_rel_sd, worst_family);
  std::printf("target <= 1e-9 relative with zero failures: %s\n",
              (max_rel_sd <= 1e-9 && failures == 0 && status_mismatch == 0 && fc_mismatch == 0)
                  ? "MET"
                  : "NOT MET");
  std::printf("time: exact %.1f ms total, qhull %.1f ms total, wall %.1f s\n", t_exact,
              t_qhull, wall);
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    if (s == "--quick") {
      a.quick = true;
      a.sweep_n = 1000;
    } else if (s == "--sweep" && i + 1 < argc) {
      a.sweep_n = std::atoi(argv[++i]);
    } else if (s == "--speed-only") {
      a.sweep = false;
    } else if (s == "--sweep-only") {
      a.speed = false;
    } else if (s == "--seed" && i + 1 < argc) {
      a.seed = std::strtoul(argv[++i], nullptr, 10);
    } else {
      std::fprintf(stderr,
                   "usage: bench_quality [--quick] [--sweep N] [--speed-only] "
                   "[--sweep-only] [--seed S]\n");
      return 2;
    }
  }
  if (a.speed) speed_table(a);
  if (a.sweep) sweep(a);
  return 0;
}
