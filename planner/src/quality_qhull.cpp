// Reference grasp quality on a full convex hull from libqhull_r (reentrant API).
#include <graspsim/planner/quality_qhull.h>

#include <graspsim/planner/error.h>

#include "quality_solver.h"

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include <Eigen/Dense>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>

namespace gs {
namespace {

using quality_internal::kRankTol;
using quality_internal::kZeroTol;

struct HullFacet {
  Eigen::VectorXd normal;  // outward unit normal
  double offset = 0.0;     // normal.x + offset = 0 on the facet
  std::vector<int> vertices;
};

struct Hull {
  bool ok = false;
  std::string message;
  std::vector<HullFacet> facets;
  double volume = 0.0;
};

// the convex hull of n points of size dim (row-major coords) with qhull "Qt"
Hull run_qhull(std::vector<double> coords, int dim, bool want_volume) {
  Hull out;
  const int n = static_cast<int>(coords.size()) / dim;
  char* errbuf = nullptr;
  std::size_t errlen = 0;
  FILE* errfile = open_memstream(&errbuf, &errlen);
  qhT qh_qh;
  qhT* qh = &qh_qh;
  qh_zero(qh, errfile);
  char cmd[] = "qhull Qt";
  const int exitcode =
      qh_new_qhull(qh, dim, n, coords.data(), False, cmd, nullptr, errfile);
  if (exitcode == 0) {
    out.ok = true;
    facetT* facet;
    FORALLfacets {
      HullFacet f;
      f.normal.resize(dim);
      for (int k = 0; k < dim; ++k) f.normal(k) = facet->normal[k];
      f.offset = facet->offset;
      vertexT* vertex;
      vertexT** vertexp;
      FOREACHvertex_(facet->vertices) f.vertices.push_back(qh_pointid(qh, vertex->point));
      out.facets.push_back(std::move(f));
    }
    if (want_volume) {
      qh_getarea(qh, qh->facet_list);
      out.volume = qh->totvol;
    }
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  std::fclose(errfile);
  if (!out.ok) {
    std::string msg(errbuf ? errbuf : "", errlen);
    // first line of qhull's report is the error itself
    const auto nl = msg.find('\n', msg.find_first_not_of("\n "));
    msg = msg.substr(0, std::min<std::size_t>(nl, 300));
    out.message = "qhull error " + std::to_string(exitcode) + ": " + msg;
  }
  std::free(errbuf);
  return out;
}

// min-norm point of the simplex conv(V) by enumerating its faces (exact reference)
Eigen::VectorXd simplex_nearest(const std::vector<Eigen::VectorXd>& V) {
  const int k = static_cast<int>(V.size());
  Eigen::VectorXd best;
  double bn = std::numeric_limits<double>::infinity();
  for (unsigned mask = 1; mask < (1u << k); ++mask) {
    std::vector<int> T;
    for (int i = 0; i < k; ++i)
      if (mask & (1u << i)) T.push_back(i);
    const int t = static_cast<int>(T.size());
    Eigen::VectorXd lam(t);
    if (t == 1) {
      lam(0) = 1.0;
    } else {
      Eigen::MatrixXd E(V[0].size(), t - 1);
      for (int c = 1; c < t; ++c) E.col(c - 1) = V[T[c]] - V[T[0]];
      const Eigen::VectorXd mu = E.colPivHouseholderQr().solve(-V[T[0]]);
      lam(0) = 1.0 - mu.sum();
      lam.tail(t - 1) = mu;
    }
    if (lam.minCoeff() < -1e-12) continue;
    Eigen::VectorXd x = Eigen::VectorXd::Zero(V[0].size());
    for (int c = 0; c < t; ++c) x += lam(c) * V[T[c]];
    if (x.norm() < bn) {
      bn = x.norm();
      best = x;
    }
  }
  return best;
}

// signed distance of the origin in a full-dimensional hull of pts (each of size dim)
struct FullResult {
  bool ok = false;
  std::string message;
  double signed_distance = 0.0;
  Eigen::VectorXd direction;
  Eigen::VectorXd nearest;  // nearest hull point when outside
  double volume = 0.0;
  int facets = 0;
};

FullResult full_dim_depth(const std::vector<Eigen::VectorXd>& pts, int dim, double s,
                          bool want_volume) {
  FullResult r;
  std::vector<double> coords;
  coords.reserve(pts.size() * dim);
  for (const auto& p : pts)
    for (int k = 0; k < dim; ++k) coords.push_back(p(k));
  const Hull h = run_qhull(coords, dim, want_volume);
  if (!h.ok) {
    r.message = h.message;
    return r;
  }
  r.facets = static_cast<int>(h.facets.size());
  r.volume = h.volume;
  // depth = min over facets of the distance -offset
  double dmin = std::numeric_limits<double>::infinity();
  const HullFacet* fmin = nullptr;
  for (const auto& f : h.facets)
    if (-f.offset < dmin) {
      dmin = -f.offset;
      fmin = &f;
    }
  if (fmin == nullptr) {
    r.message = "qhull returned no facets";
    return r;
  }
  r.ok = true;
  if (dmin > kZeroTol * s) {
    r.signed_distance = dmin;
    r.direction = fmin->normal;
    return r;
  }
  // origin on or beyond the boundary: distance to the nearest facet it is in front of
  double dist = std::numeric_limits<double>::infinity();
  Eigen::VectorXd near;
  for (const auto& f : h.facets) {
    if (f.offset <= 0.0) continue;
    std::vector<Eigen::VectorXd> V;
    for (int v : f.vertices) V.push_back(pts[v]);
    const Eigen::VectorXd x = simplex_nearest(V);
    if (x.size() > 0 && x.norm() < dist) {
      dist = x.norm();
      near = x;
    }
  }
  // no facet has the origin in front (all offsets <= 0): on the boundary
  if (!(dist > kZeroTol * s) || !std::isfinite(dist)) {
    r.signed_distance = 0.0;
    r.direction = fmin->normal;
    return r;
  }
  r.signed_distance = -dist;
  r.nearest = near;
  r.direction = -near / dist;
  return r;
}

// the qhull-based measures, with the rank check in front
QualityResult qhull_quality(const std::vector<Eigen::VectorXd>& w, bool want_volume) {
  QualityResult r;
  const int dim = static_cast<int>(w.front().size());
  const int n = static_cast<int>(w.size());
  r.dimension = dim;
  r.num_wrenches = n;
  double s = 0.0;
  for (const auto& p : w) s = std::max(s, p.norm());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // affine rank: directions (right singular vectors of the centred points) along which the
  // points spread by more than kRankTol*s
  Eigen::VectorXd c = Eigen::VectorXd::Zero(dim);
  for (const auto& p : w) c += p;
  c /= n;
  Eigen::MatrixXd A(n, dim);
  for (int i = 0; i < n; ++i) A.row(i) = (w[i] - c).transpose();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
  const Eigen::MatrixXd Vs = svd.matrixV();
  int rank = 0;
  for (int k = 0; k < dim; ++k) {
    const double spread = (A * Vs.col(k)).cwiseAbs().maxCoeff();
    if (spread > 0.5 * kRankTol * s) rank = k + 1;
  }
  r.rank = rank;
  if (!(s > 0.0)) rank = r.rank = 0;
  if (rank == dim) {
    const FullResult f = full_dim_depth(w, dim, s, want_volume);
    if (!f.ok) {
      r.status = QualityStatus::kFailed;
      r.epsilon = r.signed_distance = nan;
      r.message = f.message;
      return r;
    }
    r.status = QualityStatus::kOk;
    r.signed_distance = f.signed_distance;
    r.force_closure = f.signed_distance > 0.0;
    r.epsilon = r.force_closure ? f.signed_distance : 0.0;
    r.weakest_direction = f.direction;
    r.facets_created = f.facets;
    if (want_volume) r.volume = f.volume;
    return r;
  }
  // flat: project onto the affine span c + B y
  r.status = QualityStatus::kDegenerate;
  r.message = "the wrench set spans only " + std::to_string(rank) + " of " +
              std::to_string(dim) + " dimensions";
  r.epsilon = 0.0;
  r.force_closure = false;
  if (want_volume) r.volume = 0.0;
  const Eigen::MatrixXd B = Vs.leftCols(rank);
  const Eigen::VectorXd o = -B.transpose() * c;  // the origin, projected, in span coords
  const Eigen::VectorXd perp = -c - B * o;       // origin minus its projection
  Eigen::VectorXd near_span;                     // nearest hull point, span coords (rel. o)
  double dist_in = 0.0;
  bool inside_span = false;
  if (rank == 0) {
    near_span = Eigen::VectorXd::Zero(0);
    dist_in = 0.0;
  } else if (rank == 1) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (int i = 0; i < n; ++i) {
      const double y = B.col(0).dot(w[i] - c);
      lo = std::min(lo, y);
      hi = std::max(hi, y);
    }
    const double y0 = o(0);
    const double yc = std::clamp(y0, lo, hi);
    near_span = Eigen::VectorXd::Constant(1, yc - y0);
    dist_in = std::abs(yc - y0);
    inside_span = dist_in <= kZeroTol * s;
  } else {
    std::vector<Eigen::VectorXd> y(n);
    for (int i = 0; i < n; ++i) y[i] = B.transpose() * (w[i] - c) - o;
    const FullResult f = full_dim_depth(y, rank, s, false);
    if (!f.ok) {
      r.status = QualityStatus::kFailed;
      r.epsilon = r.signed_distance = nan;
      r.message = f.message;
      return r;
    }
    if (f.signed_distance >= 0.0) {
      inside_span = true;
      dist_in = 0.0;
    } else {
      dist_in = -f.signed_distance;
      near_span = f.nearest;
    }
  }
  const double dist = std::sqrt(dist_in * dist_in + perp.squaredNorm());
  if (!(dist > kZeroTol * s)) {
    r.signed_distance = 0.0;
    // a unit normal of the flat set
    r.weakest_direction = Vs.col(std::min(rank, dim - 1));
    return r;
  }
  // nearest point in full coordinates: origin projection + in-span offset
  Eigen::VectorXd nearest = -perp;
  if (!inside_span && near_span.size() == rank && rank > 0) nearest += B * near_span;
  r.signed_distance = -dist;
  r.weakest_direction = -nearest / nearest.norm();
  return r;
}

void check_wrenches(const std::vector<Eigen::VectorXd>& wrenches) {
  if (wrenches.empty()) throw InputError("wrenches: the wrench set is empty");
  const auto dim = wrenches.front().size();
  for (std::size_t i = 0; i < wrenches.size(); ++i) {
    if (wrenches[i].size() != dim || (dim != 3 && dim != 6))
      throw InputError("wrenches[" + std::to_string(i) + "]: must have 6 numbers (3 in "
                       "planar mode) like wrenches[0], got " +
                       std::to_string(wrenches[i].size()));
    if (!wrenches[i].allFinite())
      throw InputError("wrenches[" + std::to_string(i) + "]: not finite");
  }
}

}  // namespace

QualityResult wrench_hull_quality_qhull(const std::vector<Eigen::VectorXd>& wrenches,
                                        bool compute_volume) {
  const auto t0 = std::chrono::steady_clock::now();
  check_wrenches(wrenches);
  QualityResult r = qhull_quality(wrenches, compute_volume);
  r.time_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

QualityResult grasp_quality_qhull(const std::vector<Contact>& contacts,
                                  const QualityOptions& options) {
  return quality_internal::grasp_quality_with(contacts, options, qhull_quality);
}

bool wrench_hull_volume_qhull(const std::vector<Eigen::VectorXd>& wrenches, double* volume,
                              std::string* message) {
  GS_CHECK(volume != nullptr && message != nullptr);
  if (wrenches.empty()) {
    *volume = 0.0;
    return true;
  }
  const int dim = static_cast<int>(wrenches.front().size());
  const int n = static_cast<int>(wrenches.size());
  double s = 0.0;
  Eigen::VectorXd c = Eigen::VectorXd::Zero(dim);
  for (const auto& p : wrenches) {
    s = std::max(s, p.norm());
    c += p;
  }
  c /= n;
  Eigen::MatrixXd A(n, dim);
  for (int i = 0; i < n; ++i) A.row(i) = (wrenches[i] - c).transpose();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
  const double spread = (A * svd.matrixV().col(dim - 1)).cwiseAbs().maxCoeff();
  if (n <= dim || !(spread > 0.5 * kRankTol * s)) {
    *volume = 0.0;
    return true;
  }
  std::vector<double> coords;
  for (const auto& p : wrenches)
    for (int k = 0; k < dim; ++k) coords.push_back(p(k));
  const Hull h = run_qhull(coords, dim, true);
  if (!h.ok) {
    *message = h.message;
    return false;
  }
  *volume = h.volume;
  return true;
}

}  // namespace gs
