// The exact hull-depth solver: signed distance of the origin to the boundary of the convex
// hull of a point set in 3-D or 6-D without building the whole hull.
//  1. rank: greedy farthest-point simplex (affine dimension, a fat initial simplex);
//  2. Wolfe's minimum-norm-point algorithm: is the origin in the hull, and if not, how far;
//  3. origin inside: an expanding polytope (beneath-beyond restricted to the facets nearest
//     the origin). The polytope P is the hull of a subset of the points, so P is inside the
//     hull H. The facet F of P nearest the origin (signed offset d_F) is popped; a support
//     query h(u_F) = max_i u_F.w_i either shows that F's hyperplane supports H (h <= d_F +
//     tol: then depth(H) = d_F, since depth(P) = d_F <= depth(H) <= h(u_F)) or gives a point
//     beyond F, which is added (visible facets removed, horizon coned to the new point).
#include "quality_solver.h"

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <functional>
#include <utility>

namespace gs::quality_internal {
namespace {

template <int D>
using Vec = Eigen::Matrix<double, D, 1>;

// greedy farthest-point selection: returns the chosen point indices (rank+1 of them) and
// an orthonormal basis of their affine span (rank columns)
template <int D>
struct Spread {
  std::vector<int> chosen;
  std::vector<Vec<D>> basis;
};

template <int D>
Spread<D> greedy_simplex(const std::vector<Vec<D>>& P, double tol) {
  Spread<D> out;
  const int n = static_cast<int>(P.size());
  Vec<D> centroid = Vec<D>::Zero();
  for (const auto& p : P) centroid += p;
  centroid /= n;
  int i0 = 0;
  double best = -1.0;
  for (int i = 0; i < n; ++i) {
    const double dd = (P[i] - centroid).squaredNorm();
    if (dd > best) {
      best = dd;
      i0 = i;
    }
  }
  out.chosen.push_back(i0);
  for (int k = 0; k < D; ++k) {
    int ib = -1;
    double bd = -1.0;
    Vec<D> br = Vec<D>::Zero();
    for (int i = 0; i < n; ++i) {
      Vec<D> r = P[i] - P[i0];
      // two passes of Gram-Schmidt against the basis (classical GS loses orthogonality)
      for (int pass = 0; pass < 2; ++pass)
        for (const auto& q : out.basis) r -= q.dot(r) * q;
      const double dd = r.squaredNorm();
      if (dd > bd) {
        bd = dd;
        ib = i;
        br = r;
      }
    }
    if (ib < 0 || std::sqrt(bd) <= tol) break;
    out.basis.push_back(br / std::sqrt(bd));
    out.chosen.push_back(ib);
  }
  return out;
}

// a unit vector orthogonal to the (fewer than D) orthonormal basis vectors
template <int D>
Vec<D> orthogonal_complement_vector(const std::vector<Vec<D>>& basis) {
  Vec<D> best = Vec<D>::Zero();
  double bn = -1.0;
  for (int k = 0; k < D; ++k) {
    Vec<D> r = Vec<D>::Unit(k);
    for (int pass = 0; pass < 2; ++pass)
      for (const auto& q : basis) r -= q.dot(r) * q;
    if (r.norm() > bn) {
      bn = r.norm();
      best = r;
    }
  }
  return best / bn;
}

// Wolfe's minimum-norm-point algorithm (Wolfe 1976, "Finding the nearest point in a
// polytope"): corrals of affinely independent points, affine minimisers, line searches.
template <int D>
struct MinNorm {
  Vec<D> x = Vec<D>::Zero();
  bool converged = false;
  int iterations = 0;
};

template <int D>
MinNorm<D> wolfe(const std::vector<Vec<D>>& P, double s) {
  MinNorm<D> out;
  const int n = static_cast<int>(P.size());
  int i0 = 0;
  for (int i = 1; i < n; ++i)
    if (P[i].squaredNorm() < P[i0].squaredNorm()) i0 = i;
  std::vector<int> S{i0};
  std::vector<double> lam{1.0};
  Vec<D> x = P[i0];
  const double zero_abs = 1e-3 * kZeroTol * s;  // well below the classification threshold
  const int max_major = 20 * n + 100;
  using Mat = Eigen::Matrix<double, D, Eigen::Dynamic, 0, D, D + 1>;
  using VecX = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, D + 1, 1>;
  for (int major = 0; major < max_major; ++major) {
    out.iterations = major + 1;
    const double xn = x.norm();
    if (xn <= zero_abs) {
      out.converged = true;
      break;
    }
    int j = 0;
    double xp = x.dot(P[0]);
    for (int i = 1; i < n; ++i) {
      const double v = x.dot(P[i]);
      if (v < xp) {
        xp = v;
        j = i;
      }
    }
    // duality gap in distance units: dist is in [xp/|x|, |x|]
    if (xn - xp / xn <= kHullTol * s) {
      out.converged = true;
      break;
    }
    if (std::find(S.begin(), S.end(), j) != S.end() ||
        static_cast<int>(S.size()) > D) {
      // no further progress is representable: x is optimal up to rounding
      out.converged = (xn - xp / xn) <= 1e3 * kHullTol * s;
      break;
    }
    S.push_back(j);
    lam.push_back(0.0);
    for (int minor = 0; minor <= D + 2; ++minor) {
      // affine minimiser y = p0 + E mu of the corral
      const int k = static_cast<int>(S.size());
      VecX alpha(k);
      if (k == 1) {
        alpha(0) = 1.0;
      } else {
        Mat E(D, k - 1);
        for (int c = 1; c < k; ++c) E.col(c - 1) = P[S[c]] - P[S[0]];
        Eigen::ColPivHouseholderQR<Mat> qr(E);
        qr.setThreshold(1e-12);
        if (minor == 0 && qr.rank() < k - 1) {
          // the new point is affinely dependent on the corral: x cannot improve
          S.pop_back();
          lam.pop_back();
          out.converged = true;
          out.x = x;
          return out;
        }
        const VecX mu = qr.solve(-P[S[0]]);
        alpha(0) = 1.0 - mu.sum();
        alpha.tail(k - 1) = mu;
      }
      bool all_pos = true;
      for (int c = 0; c < k; ++c)
        if (!(alpha(c) > 0.0)) all_pos = false;
      if (all_pos) {
        for (int c = 0; c < k; ++c) lam[c] = alpha(c);
        break;
      }
      // line search from lam toward alpha until a weight hits zero
      double theta = 1.0;
      int drop = -1;
      for (int c = 0; c < k; ++c) {
        if (alpha(c) <= 0.0 && lam[c] - alpha(c) > 0.0) {
          const double t = lam[c] / (lam[c] - alpha(c));
          if (t < theta || drop < 0) {
            theta = std::min(theta, t);
            drop = c;
          }
        }
      }
      for (int c = 0; c < k; ++c) lam[c] = (1.0 - theta) * lam[c] + theta * alpha(c);
      if (drop >= 0) lam[drop] = 0.0;
      std::vector<int> S2;
      std::vector<double> l2;
      for (int c = 0; c < k; ++c)
        if (lam[c] > 0.0) {
          S2.push_back(S[c]);
          l2.push_back(lam[c]);
        }
      S.swap(S2);
      lam.swap(l2);
      if (S.empty()) return out;  // cannot happen with exact weights
      double sum = 0.0;
      for (double l : lam) sum += l;
      for (double& l : lam) l /= sum;
    }
    x.setZero();
    for (std::size_t c = 0; c < S.size(); ++c) x += lam[c] * P[S[c]];
  }
  out.x = x;
  return out;
}

// the expanding polytope, simplicial facets. Facet data lives in separate arrays (topology,
// planes, per-insertion marks, bookkeeping) so that the visibility search and the ridge walks
// touch little memory, and the arrays are kept per thread across calls (no allocation, no
// page faults on fresh memory once warm).
template <int D>
struct ExpanderTopo {
  std::array<int, D> v;   // vertex indices
  std::array<int, D> nb;  // nb[k]: the facet across the ridge opposite v[k]
};
template <int D>
struct ExpanderPlane {
  Vec<D> u;  // outward unit normal
  double d;  // offset: u.x = d on the facet
};
struct ExpanderMark {
  double vd = 0.0;      // signed distance of the point being added (valid when stamp matches)
  unsigned stamp = 0;   // insertion that last visited the facet
  unsigned vis = 0;     // insertion that found it visible
};
struct ExpanderBook {
  unsigned gen = 0;
  bool alive = false;
  bool exact = true;  // plane computed from the vertices (not from the pencil)
};
struct ExpanderEntry {
  double d;
  int id;
  unsigned gen;
  bool operator>(const ExpanderEntry& o) const { return d > o.d; }
};
struct ExpanderHorizon {
  int vis, slot, other;
};
template <int D>
struct ExpanderWork {
  std::vector<ExpanderTopo<D>> topo;
  std::vector<ExpanderPlane<D>> plane;
  std::vector<ExpanderMark> mark;
  std::vector<ExpanderBook> book;
  std::vector<std::array<int, D>> cone;  // while visible: the new facet on ridge opposite v[k]
  std::vector<int> free;
  std::vector<ExpanderEntry> heap;
  std::vector<int> visible;
  std::vector<ExpanderHorizon> horizon;
  void clear() {
    topo.clear();
    plane.clear();
    mark.clear();
    book.clear();
    cone.clear();
    free.clear();
    heap.clear();
    visible.clear();
    horizon.clear();
  }
};

template <int D>
class Expander {
 public:
  Expander(const std::vector<Vec<D>>& P, double s, ExpanderWork<D>* work)
      : P_(P), tol_(kHullTol * s), s_(s), w_(*work) {
    w_.clear();
  }

  struct Outcome {
    bool ok = false;
    double d = 0.0;
    Vec<D> u = Vec<D>::Zero();
    std::string message;
    int support_queries = 0;
    int facets_created = 0;
  };

  Outcome run(const std::vector<int>& simplex) {
    Outcome out;
    interior_.setZero();
    for (int i : simplex) interior_ += P_[i];
    interior_ /= static_cast<double>(simplex.size());
    // the D+1 facets of the initial simplex: facet k omits simplex[k]
    for (int k = 0; k <= D; ++k) {
      ExpanderTopo<D> t;
      int q = 0;
      for (int j = 0; j <= D; ++j) {
        if (j == k) continue;
        t.v[q] = simplex[j];
        t.nb[q] = j;  // the facet across the ridge opposite simplex[j] omits simplex[j]
        ++q;
      }
      ExpanderPlane<D> pl;
      if (!plane(t.v, &pl)) {
        out.message = "initial simplex is degenerate";
        return out;
      }
      add_facet(t, pl, true);
    }
    const long max_facets = 4000000;
    while (!w_.heap.empty()) {
      std::pop_heap(w_.heap.begin(), w_.heap.end(), std::greater<ExpanderEntry>());
      const ExpanderEntry e = w_.heap.back();
      w_.heap.pop_back();
      const int id = e.id;
      if (!w_.book[id].alive || w_.book[id].gen != e.gen) continue;
      // planes of coned facets come from the pencil of their two parents; recompute the
      // popped facet's plane from its vertices before trusting it
      if (!w_.book[id].exact) {
        const double d_old = w_.plane[id].d;
        if (!plane(w_.topo[id].v, &w_.plane[id])) {
          out.message = "degenerate facet while expanding (numerical trouble)";
          return out;
        }
        w_.book[id].exact = true;
        if (w_.plane[id].d > d_old + tol_) {
          push(w_.plane[id].d, id);
          continue;
        }
      }
      const ExpanderPlane<D> f = w_.plane[id];
      // support query
      ++out.support_queries;
      int j = 0;
      double h = f.u.dot(P_[0]);
      for (int i = 1; i < static_cast<int>(P_.size()); ++i) {
        const double v = f.u.dot(P_[i]);
        if (v > h) {
          h = v;
          j = i;
        }
      }
      if (!std::isfinite(h)) {
        out.message = "non-finite support value";
        return out;
      }
      ub_ = std::min(ub_, h);
      if (h - f.d <= tol_) {
        out.ok = true;
        out.d = f.d;
        out.u = f.u;
        out.facets_created = created_;
        return out;
      }
      if (!insert(j, id, h - f.d, &out.message)) return out;
      if (created_ > max_facets) {
        out.message = "facet limit exceeded";
        return out;
      }
    }
    out.message = "expanding polytope ran out of facets";
    return out;
  }

 private:
  // adds point j, which lies vd_start > tol beyond facet id: removes the facets visible
  // from it and cones the horizon to it
  bool insert(int j, int id, double vd_start, std::string* message) {
    // facets visible from P_[j], breadth-first from f (the visible set is connected)
    const Vec<D> pj = P_[j];
    const unsigned st = ++stamp_;
    auto& visible = w_.visible;
    auto& horizon = w_.horizon;
    visible.clear();
    horizon.clear();
    visible.push_back(id);
    w_.mark[id] = {vd_start, st, st};
    for (std::size_t a = 0; a < visible.size(); ++a) {
      const int vid = visible[a];
      for (int k = 0; k < D; ++k) {
        const int nid = w_.topo[vid].nb[k];
        ExpanderMark& m = w_.mark[nid];
        if (m.stamp != st) {
          const ExpanderPlane<D>& pl = w_.plane[nid];
          m.stamp = st;
          m.vd = pl.u.dot(pj) - pl.d;
          if (m.vd > tol_) {
            m.vis = st;
            visible.push_back(nid);
          }
        }
        if (m.vis != st) horizon.push_back({vid, k, nid});
      }
    }
    if (w_.cone.size() < w_.topo.size()) w_.cone.resize(w_.topo.size());
    // cone the horizon ridges to the new point
    for (const ExpanderHorizon& hz : horizon) {
      ExpanderTopo<D> g;
      g.v = w_.topo[hz.vis].v;
      g.v[hz.slot] = j;
      g.nb.fill(-1);
      g.nb[hz.slot] = hz.other;
      // the hyperplane through the ridge and the new point is in the pencil of the two
      // planes meeting at the ridge: (-b) plane_V + a plane_N, a = dist_V(p) > 0,
      // b = dist_N(p) <= tol
      const ExpanderPlane<D>& pv = w_.plane[hz.vis];
      const ExpanderPlane<D>& po = w_.plane[hz.other];
      const double a = w_.mark[hz.vis].vd, b = w_.mark[hz.other].vd;
      ExpanderPlane<D> pl;
      pl.u = (-b) * pv.u + a * po.u;
      const double nu = pl.u.norm();
      bool exact = false;
      if (nu > 0.25 * (a + std::abs(b))) {
        pl.u /= nu;
        pl.d = ((-b) * pv.d + a * po.d) / nu;
      } else if (!plane(g.v, &pl)) {
        *message = "degenerate facet while expanding (numerical trouble)";
        return false;
      } else {
        exact = true;
      }
      const int gid = add_facet(g, pl, exact);
      w_.cone[hz.vis][hz.slot] = gid;
      // the horizon neighbour now points to the new facet
      auto& onb = w_.topo[hz.other].nb;
      bool relinked = false;
      for (int k = 0; k < D; ++k)
        if (onb[k] == hz.vis) {
          onb[k] = gid;
          relinked = true;
          break;
        }
      if (!relinked) {
        *message = "inconsistent facet adjacency (numerical trouble)";
        return false;
      }
    }
    // link the new facets across their ridges through the new point: for the cone facet
    // on ridge (V minus v_k) and its ridge opposite v_q, rotate around the sub-ridge
    // sigma = V minus {v_k, v_q} through the visible facets to the next horizon ridge
    for (const ExpanderHorizon& hz : horizon) {
      const int gid = w_.cone[hz.vis][hz.slot];
      for (int q = 0; q < D; ++q) {
        if (q == hz.slot || w_.topo[gid].nb[q] >= 0) continue;
        // in the current facet: sd = slot of the vertex dropped to cross on, sk = slot of
        // the other vertex outside sigma
        int cur = hz.vis;
        int sd = q;
        int sk = hz.slot;
        bool found = false;
        for (int steps = 0; steps < 1000000; ++steps) {
          const ExpanderTopo<D>& c = w_.topo[cur];
          const int nxt = c.nb[sd];
          if (w_.mark[nxt].vis != st) {
            const int hid = w_.cone[cur][sd];
            w_.topo[gid].nb[q] = hid;
            w_.topo[hid].nb[sk] = gid;
            found = true;
            break;
          }
          const ExpanderTopo<D>& x = w_.topo[nxt];
          const int keep = c.v[sk];
          int t = -1, r2 = -1;
          for (int r = 0; r < D; ++r) {
            if (x.nb[r] == cur) t = r;
            if (x.v[r] == keep) r2 = r;
          }
          if (t < 0 || r2 < 0 || t == r2) break;
          sk = t;
          sd = r2;
          cur = nxt;
        }
        if (!found) {
          *message = "horizon is not a closed ridge cycle (numerical trouble)";
          return false;
        }
      }
    }
    for (int vid : visible) kill(vid);
    return true;
  }

  // hyperplane through the vertices v, oriented away from the interior point
  bool plane(const std::array<int, D>& v, ExpanderPlane<D>* out) const {
    Eigen::Matrix<double, D, D - 1> A;
    const Vec<D>& p0 = P_[v[0]];
    for (int k = 1; k < D; ++k) A.col(k - 1) = P_[v[k]] - p0;
    Eigen::HouseholderQR<Eigen::Matrix<double, D, D - 1>> qr(A);
    Vec<D> u = qr.householderQ() * Vec<D>::Unit(D - 1);
    const double nu = u.norm();
    if (!(nu > 0.5)) return false;
    u /= nu;
    // a vertex in the affine span of the others would leave u undetermined
    for (int k = 0; k < D - 1; ++k)
      if (!(std::abs(qr.matrixQR()(k, k)) > 1e-14 * s_)) return false;
    const double side = u.dot(interior_ - p0);
    if (side > 0.0) u = -u;
    double d = 0.0;
    for (int k = 0; k < D; ++k) d += u.dot(P_[v[k]]);
    out->u = u;
    out->d = d / D;
    return std::isfinite(out->d);
  }

  void push(double d, int id) {
    w_.heap.push_back({d, id, w_.book[id].gen});
    std::push_heap(w_.heap.begin(), w_.heap.end(), std::greater<ExpanderEntry>());
  }

  int add_facet(const ExpanderTopo<D>& t, const ExpanderPlane<D>& pl, bool exact) {
    int id;
    if (!w_.free.empty()) {
      id = w_.free.back();
      w_.free.pop_back();
      w_.topo[id] = t;
      w_.plane[id] = pl;
      ++w_.book[id].gen;
    } else {
      id = static_cast<int>(w_.topo.size());
      w_.topo.push_back(t);
      w_.plane.push_back(pl);
      w_.mark.push_back(ExpanderMark{});
      w_.book.push_back(ExpanderBook{});
    }
    w_.book[id].alive = true;
    w_.book[id].exact = exact;
    // a facet beyond the best upper bound on the depth is never popped
    if (pl.d <= ub_ + tol_) push(pl.d, id);
    ++created_;
    return id;
  }

  void kill(int id) {
    w_.book[id].alive = false;
    w_.free.push_back(id);
  }

  const std::vector<Vec<D>>& P_;
  double tol_;
  double s_;
  ExpanderWork<D>& w_;
  Vec<D> interior_ = Vec<D>::Zero();
  unsigned stamp_ = 0;
  long created_ = 0;
  double ub_ = std::numeric_limits<double>::infinity();  // min support value seen
};

template <int D>
DepthResult solve(const std::vector<Eigen::VectorXd>& points) {
  DepthResult r;
  std::vector<Vec<D>> P(points.size());
  double s = 0.0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    P[i] = points[i];
    s = std::max(s, P[i].norm());
  }
  r.scale = s;
  if (!(s > 0.0)) {
    // every point is the origin: a flat set with the origin in it
    r.kind = DepthKind::kFlat;
    r.rank = 0;
    r.signed_distance = 0.0;
    r.direction = Vec<D>::Unit(0);
    return r;
  }
  const Spread<D> spread = greedy_simplex<D>(P, kRankTol * s);
  r.rank = static_cast<int>(spread.basis.size());
  const MinNorm<D> mn = wolfe<D>(P, s);
  r.support_queries = mn.iterations;
  if (!mn.converged || !mn.x.allFinite()) {
    r.kind = DepthKind::kFailed;
    r.message = "minimum-norm-point iteration did not converge";
    return r;
  }
  const double dist = mn.x.norm();
  const bool outside = dist > kZeroTol * s;
  if (r.rank < D) {
    r.kind = DepthKind::kFlat;
    if (outside) {
      r.signed_distance = -dist;
      r.direction = -mn.x / dist;
    } else {
      r.signed_distance = 0.0;
      r.direction = orthogonal_complement_vector<D>(spread.basis);
    }
    return r;
  }
  if (outside) {
    r.kind = DepthKind::kOutside;
    r.signed_distance = -dist;
    r.direction = -mn.x / dist;
    return r;
  }
  // the expander's arrays are reused by every call on this thread
  thread_local ExpanderWork<D> work;
  Expander<D> ex(P, s, &work);
  const auto out = ex.run(spread.chosen);
  r.support_queries += out.support_queries;
  r.facets_created = out.facets_created;
  if (!out.ok) {
    r.kind = DepthKind::kFailed;
    r.message = out.message;
    return r;
  }
  r.direction = out.u;
  if (out.d > kZeroTol * s) {
    r.kind = DepthKind::kInside;
    r.signed_distance = out.d;
  } else if (out.d >= -1e3 * kZeroTol * s) {
    r.kind = DepthKind::kBoundary;
    r.signed_distance = 0.0;
  } else {
    // a supporting hyperplane with the origin clearly outside contradicts Wolfe
    r.kind = DepthKind::kFailed;
    r.message = "inconsistent inside/outside classification (numerical trouble)";
  }
  return r;
}

}  // namespace

DepthResult hull_depth(const std::vector<Eigen::VectorXd>& points) {
  if (points.empty()) {
    DepthResult r;
    r.kind = DepthKind::kFlat;
    r.message = "no wrenches";
    return r;
  }
  const auto dim = points.front().size();
  if (dim == 6) return solve<6>(points);
  if (dim == 3) return solve<3>(points);
  DepthResult r;
  r.kind = DepthKind::kFailed;
  r.message = "wrench dimension must be 3 or 6";
  return r;
}

}  // namespace gs::quality_internal
