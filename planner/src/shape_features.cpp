// Pair features (thesis Eq. 4.1, 4.2); conventions in shape_features.h.
#include <graspsim/planner/shape_features.h>

#include <graspsim/planner/error.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

namespace gs {

void validate(const FeatureOptions& options) {
  if (!std::isfinite(options.distance_scale) || options.distance_scale <= 0.0) {
    throw InputError("feature option distance_scale must be finite and > 0 (m per rad), got " +
                     std::to_string(options.distance_scale));
  }
}

Eigen::Vector3d pair_feature(const Eigen::Vector3d& p_i, const Eigen::Vector3d& n_i,
                             const Eigen::Vector3d& p_j, const Eigen::Vector3d& n_j,
                             bool* swapped) {
  const Eigen::Vector3d v = p_j - p_i;
  const double d = v.norm();
  if (swapped != nullptr) *swapped = false;
  if (!(d > 0.0)) return {0.0, std::numbers::pi / 2, std::numbers::pi / 2};
  const Eigen::Vector3d u = v / d;
  const double t1 = std::acos(std::clamp(n_i.dot(u), -1.0, 1.0));
  const double t2 = std::acos(std::clamp(n_j.dot(u), -1.0, 1.0));
  if (t1 + t2 <= std::numbers::pi) return {d, t1, t2};
  if (swapped != nullptr) *swapped = true;
  return {d, std::numbers::pi - t2, std::numbers::pi - t1};
}

FeatureSet compute_features(const std::vector<SurfaceSample>& samples) {
  FeatureSet out;
  const int n = static_cast<int>(samples.size());
  const size_t count = static_cast<size_t>(n) * static_cast<size_t>(std::max(n - 1, 0)) / 2;
  out.f.reserve(count);
  out.pairs.reserve(count);
  for (int i = 0; i < n; ++i) {
    const SurfaceSample& a = samples[static_cast<size_t>(i)];
    for (int j = i + 1; j < n; ++j) {
      const SurfaceSample& b = samples[static_cast<size_t>(j)];
      bool swapped = false;
      out.f.push_back(pair_feature(a.p, a.n, b.p, b.n, &swapped));
      out.pairs.push_back(swapped ? std::array<int, 2>{j, i} : std::array<int, 2>{i, j});
    }
  }
  return out;
}

double feature_difference(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                          const FeatureOptions& options) {
  const double dd = (a[0] - b[0]) / options.distance_scale;
  const double d1 = a[1] - b[1], d2 = a[2] - b[2];
  return std::sqrt(dd * dd + d1 * d1 + d2 * d2);
}

}  // namespace gs
