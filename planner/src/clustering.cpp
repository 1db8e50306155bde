// k-medoids clustering of rigid poses with a seeded k-means++ start; see clustering.h.
#include <graspsim/planner/clustering.h>

#include <graspsim/planner/error.h>
#include <graspsim/planner/sampling.h>
#include <graspsim/planner/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

namespace gs {

namespace {

struct Run {
  std::vector<int> medoids;  // positions in the working set
  std::vector<int> labels;   // per working point: group index
  double cost = 0.0;
};

// distances among the working set, row-major n x n
struct DistanceMatrix {
  int n = 0;
  std::vector<float> d;
  float operator()(int i, int j) const { return d[static_cast<size_t>(i) * static_cast<size_t>(n) + static_cast<size_t>(j)]; }
};

Run kmedoids(const DistanceMatrix& D, const std::vector<int>& work, int k, int max_iterations, std::mt19937_64& rng) {
  const int n = static_cast<int>(work.size());
  Run r;
  k = std::min(k, n);
  // k-means++ seeding: the first centre uniformly, then with probability ~ D(x)^2
  std::vector<double> nearest(static_cast<size_t>(n), std::numeric_limits<double>::infinity());
  int first = std::min(n - 1, static_cast<int>(uniform01(rng) * n));
  r.medoids.push_back(first);
  while (static_cast<int>(r.medoids.size()) < k) {
    const int last = r.medoids.back();
    double total = 0.0;
    for (int i = 0; i < n; ++i) {
      const double d = D(work[static_cast<size_t>(i)], work[static_cast<size_t>(last)]);
      nearest[static_cast<size_t>(i)] = std::min(nearest[static_cast<size_t>(i)], d * d);
      total += nearest[static_cast<size_t>(i)];
    }
    if (!(total > 0.0)) break;  // every point coincides with a centre
    double u = uniform01(rng) * total;
    int pick = n - 1;
    for (int i = 0; i < n; ++i) {
      u -= nearest[static_cast<size_t>(i)];
      if (u < 0.0) {
        pick = i;
        break;
      }
    }
    r.medoids.push_back(pick);
  }
  k = static_cast<int>(r.medoids.size());
  r.labels.assign(static_cast<size_t>(n), 0);
  for (int iter = 0; iter < max_iterations; ++iter) {
    // assignment
    for (int i = 0; i < n; ++i) {
      int best = 0;
      float bd = std::numeric_limits<float>::infinity();
      for (int c = 0; c < k; ++c) {
        const float d = D(work[static_cast<size_t>(i)], work[static_cast<size_t>(r.medoids[static_cast<size_t>(c)])]);
        if (d < bd) {
          bd = d;
          best = c;
        }
      }
      r.labels[static_cast<size_t>(i)] = best;
    }
    // medoid update: the member with the least summed distance to its group
    bool changed = false;
    std::vector<std::vector<int>> members(static_cast<size_t>(k));
    for (int i = 0; i < n; ++i) members[static_cast<size_t>(r.labels[static_cast<size_t>(i)])].push_back(i);
    for (int c = 0; c < k; ++c) {
      const auto& m = members[static_cast<size_t>(c)];
      if (m.empty()) continue;
      int best = r.medoids[static_cast<size_t>(c)];
      double best_sum = std::numeric_limits<double>::infinity();
      for (int i : m) {
        double s = 0.0;
        for (int j : m) s += D(work[static_cast<size_t>(i)], work[static_cast<size_t>(j)]);
        if (s < best_sum - 1e-12) {
          best_sum = s;
          best = i;
        }
      }
      if (best != r.medoids[static_cast<size_t>(c)]) {
        r.medoids[static_cast<size_t>(c)] = best;
        changed = true;
      }
    }
    if (!changed) break;
  }
  r.cost = 0.0;
  for (int i = 0; i < n; ++i) {
    r.cost += D(work[static_cast<size_t>(i)], work[static_cast<size_t>(r.medoids[static_cast<size_t>(r.labels[static_cast<size_t>(i)])])]);
  }
  return r;
}

double silhouette(const DistanceMatrix& D, const std::vector<int>& work, const Run& r) {
  const int n = static_cast<int>(work.size());
  const int k = static_cast<int>(r.medoids.size());
  if (k < 2) return 0.0;
  std::vector<int> size(static_cast<size_t>(k), 0);
  for (int l : r.labels) ++size[static_cast<size_t>(l)];
  double total = 0.0;
  std::vector<double> sum(static_cast<size_t>(k));
  for (int i = 0; i < n; ++i) {
    std::fill(sum.begin(), sum.end(), 0.0);
    for (int j = 0; j < n; ++j) sum[static_cast<size_t>(r.labels[static_cast<size_t>(j)])] += D(work[static_cast<size_t>(i)], work[static_cast<size_t>(j)]);
    const int own = r.labels[static_cast<size_t>(i)];
    if (size[static_cast<size_t>(own)] <= 1) continue;  // singleton: silhouette 0
    const double a = sum[static_cast<size_t>(own)] / (size[static_cast<size_t>(own)] - 1);
    double b = std::numeric_limits<double>::infinity();
    for (int c = 0; c < k; ++c) {
      if (c != own && size[static_cast<size_t>(c)] > 0) b = std::min(b, sum[static_cast<size_t>(c)] / size[static_cast<size_t>(c)]);
    }
    const double m = std::max(a, b);
    if (m > 0.0 && std::isfinite(b)) total += (b - a) / m;
  }
  return total / n;
}

}  // namespace

double pose_distance(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double rotation_scale) {
  const double dt = (a.translation() - b.translation()).norm();
  // trace(R1^T R2) is the sum of the elementwise products (9 products, not a matrix product)
  const double tr = a.linear().cwiseProduct(b.linear()).sum();
  const double c = std::clamp((tr - 1.0) / 2.0, -1.0, 1.0);
  const double ang = std::acos(c);
  return std::sqrt(dt * dt + rotation_scale * rotation_scale * ang * ang);
}

ClusterResult cluster_poses(const std::vector<Eigen::Isometry3d>& poses, const ClusterOptions& o,
                            std::mt19937_64& rng) {
  if (o.k < 0) throw InputError("cluster option k must be >= 0 (0 = automatic), got " + std::to_string(o.k));
  if (o.k == 0 && o.k_max < 2) throw InputError("cluster option k_max must be >= 2, got " + std::to_string(o.k_max));
  if (!std::isfinite(o.rotation_scale) || o.rotation_scale <= 0.0) {
    throw InputError("cluster option rotation_scale must be finite and > 0 (m per rad), got " + format_number(o.rotation_scale));
  }
  if (o.max_iterations < 1) throw InputError("cluster option max_iterations must be >= 1, got " + std::to_string(o.max_iterations));
  if (o.min_group_size < 1) throw InputError("cluster option min_group_size must be >= 1, got " + std::to_string(o.min_group_size));
  if (o.max_points < 2) throw InputError("cluster option max_points must be >= 2, got " + std::to_string(o.max_points));

  ClusterResult out;
  const int n = static_cast<int>(poses.size());
  out.labels.assign(static_cast<size_t>(n), -1);
  if (n == 0) return out;

  // the working subset (all poses unless there are more than max_points)
  std::vector<int> subset(static_cast<size_t>(n));
  std::iota(subset.begin(), subset.end(), 0);
  if (n > o.max_points) {
    for (int i = 0; i < o.max_points; ++i) {
      const int j = i + std::min(n - i - 1, static_cast<int>(uniform01(rng) * (n - i)));
      std::swap(subset[static_cast<size_t>(i)], subset[static_cast<size_t>(j)]);
    }
    subset.resize(static_cast<size_t>(o.max_points));
    std::sort(subset.begin(), subset.end());
  }
  const int m = static_cast<int>(subset.size());
  DistanceMatrix D;
  D.n = m;
  D.d.assign(static_cast<size_t>(m) * static_cast<size_t>(m), 0.0f);
  for (int i = 0; i < m; ++i) {
    for (int j = i + 1; j < m; ++j) {
      const float d = static_cast<float>(pose_distance(poses[static_cast<size_t>(subset[static_cast<size_t>(i)])],
                                                       poses[static_cast<size_t>(subset[static_cast<size_t>(j)])], o.rotation_scale));
      D.d[static_cast<size_t>(i) * static_cast<size_t>(m) + static_cast<size_t>(j)] = d;
      D.d[static_cast<size_t>(j) * static_cast<size_t>(m) + static_cast<size_t>(i)] = d;
    }
  }

  // isolated poses first: those whose distance to their q-th nearest neighbour (q =
  // max(2, min_group_size)) exceeds kIsolation times the median of that distance. k-means++
  // seeds prefer far points, so an isolated pose would otherwise take a group of its own.
  constexpr double kIsolation = 6.0;
  std::vector<int> work;
  std::vector<int> outlier_pos;
  {
    const int q = std::min(m - 1, std::max(2, o.min_group_size));
    std::vector<float> knn(static_cast<size_t>(m), 0.0f), row(static_cast<size_t>(m));
    if (q >= 1 && o.min_group_size > 1) {
      for (int i = 0; i < m; ++i) {
        for (int j = 0; j < m; ++j) row[static_cast<size_t>(j)] = D(i, j);
        std::nth_element(row.begin(), row.begin() + q, row.end());  // row[0] is the 0 self-distance
        knn[static_cast<size_t>(i)] = row[static_cast<size_t>(q)];
      }
    }
    std::vector<float> sorted = knn;
    std::nth_element(sorted.begin(), sorted.begin() + m / 2, sorted.end());
    const double median = sorted[static_cast<size_t>(m / 2)];
    for (int i = 0; i < m; ++i) {
      if (median > 0.0 && knn[static_cast<size_t>(i)] > kIsolation * median) {
        outlier_pos.push_back(i);
      } else {
        work.push_back(i);
      }
    }
  }
  Run best;
  for (int round = 0; round < 6; ++round) {
    const int wn = static_cast<int>(work.size());
    if (wn == 0) break;
    if (o.k > 0) {
      best = kmedoids(D, work, o.k, o.max_iterations, rng);
      out.silhouette = silhouette(D, work, best);
    } else {
      double best_s = -2.0;
      for (int k = 2; k <= std::min(o.k_max, wn - 1); ++k) {
        Run r = kmedoids(D, work, k, o.max_iterations, rng);
        const double s = silhouette(D, work, r);
        if (s > best_s + 1e-9) {
          best_s = s;
          best = std::move(r);
        }
      }
      if (best_s < -1.5) best = kmedoids(D, work, 1, o.max_iterations, rng);
      out.silhouette = std::max(0.0, best_s);
    }
    // dissolve groups below the minimum size (outliers) and cluster the rest again
    std::vector<int> size(best.medoids.size(), 0);
    for (int l : best.labels) ++size[static_cast<size_t>(l)];
    if (o.min_group_size <= 1 || wn <= o.min_group_size) break;
    std::vector<int> keep;
    bool dropped = false;
    for (int i = 0; i < wn; ++i) {
      if (size[static_cast<size_t>(best.labels[static_cast<size_t>(i)])] < o.min_group_size) {
        outlier_pos.push_back(work[static_cast<size_t>(i)]);
        dropped = true;
      } else {
        keep.push_back(work[static_cast<size_t>(i)]);
      }
    }
    if (!dropped) break;
    work = keep;
    best = Run{};
  }
  if (best.medoids.empty() && !work.empty()) best = kmedoids(D, work, 1, o.max_iterations, rng);

  // groups in input indices; every pose not in the subset goes to its nearest medoid
  const int k = static_cast<int>(best.medoids.size());
  std::vector<int> medoid_input(static_cast<size_t>(k));
  for (int c = 0; c < k; ++c) medoid_input[static_cast<size_t>(c)] = subset[static_cast<size_t>(work[static_cast<size_t>(best.medoids[static_cast<size_t>(c)])])];
  std::vector<PoseGroup> groups(static_cast<size_t>(k));
  for (int c = 0; c < k; ++c) groups[static_cast<size_t>(c)].medoid = medoid_input[static_cast<size_t>(c)];
  std::vector<char> is_outlier(static_cast<size_t>(n), 0);
  for (int p : outlier_pos) is_outlier[static_cast<size_t>(subset[static_cast<size_t>(p)])] = 1;
  std::vector<int> label_of(static_cast<size_t>(n), -1);
  for (size_t i = 0; i < work.size(); ++i) label_of[static_cast<size_t>(subset[static_cast<size_t>(work[i])])] = best.labels[i];
  for (int i = 0; i < n && k > 0; ++i) {
    if (is_outlier[static_cast<size_t>(i)]) continue;
    if (label_of[static_cast<size_t>(i)] < 0) {
      int bc = 0;
      double bd = std::numeric_limits<double>::infinity();
      for (int c = 0; c < k; ++c) {
        const double d = pose_distance(poses[static_cast<size_t>(i)], poses[static_cast<size_t>(medoid_input[static_cast<size_t>(c)])], o.rotation_scale);
        if (d < bd) {
          bd = d;
          bc = c;
        }
      }
      label_of[static_cast<size_t>(i)] = bc;
    }
    groups[static_cast<size_t>(label_of[static_cast<size_t>(i)])].members.push_back(i);
  }
  for (PoseGroup& g : groups) {
    double s = 0.0;
    for (int i : g.members) s += pose_distance(poses[static_cast<size_t>(i)], poses[static_cast<size_t>(g.medoid)], o.rotation_scale);
    g.mean_distance = g.members.empty() ? 0.0 : s / static_cast<double>(g.members.size());
  }
  std::vector<int> order(static_cast<size_t>(k));
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    if (groups[static_cast<size_t>(a)].members.size() != groups[static_cast<size_t>(b)].members.size()) {
      return groups[static_cast<size_t>(a)].members.size() > groups[static_cast<size_t>(b)].members.size();
    }
    return groups[static_cast<size_t>(a)].medoid < groups[static_cast<size_t>(b)].medoid;
  });
  std::vector<int> rank(static_cast<size_t>(k));
  for (int r = 0; r < k; ++r) {
    out.groups.push_back(groups[static_cast<size_t>(order[static_cast<size_t>(r)])]);
    rank[static_cast<size_t>(order[static_cast<size_t>(r)])] = r;
  }
  for (int i = 0; i < n; ++i) {
    if (is_outlier[static_cast<size_t>(i)]) {
      out.outliers.push_back(i);
    } else if (label_of[static_cast<size_t>(i)] >= 0) {
      out.labels[static_cast<size_t>(i)] = rank[static_cast<size_t>(label_of[static_cast<size_t>(i)])];
    }
  }
  out.k = k;
  return out;
}

}  // namespace gs
