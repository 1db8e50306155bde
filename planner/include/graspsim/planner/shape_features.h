// Pair features of a sampled surface (thesis Eq. 4.1, after Li & Pollard 2005): for every pair
// of samples (i, j), f = [d, theta1, theta2] with
//   u      = (p_j - p_i) / d,   d = |p_j - p_i|            (m)
//   theta1 = angle between n_i and u, in [0, pi]           (rad)
//   theta2 = angle between n_j and u, in [0, pi]           (rad)
// The normals are the surface normals that face the other body at a contact: outward for an
// object, into the hand for hand samples (so that a hand patch lying on an object patch has
// equal features). A pair has two orders, (i, j) giving [d, t1, t2] and (j, i) giving
// [d, pi - t2, pi - t1]; the stored order is the one with theta1 + theta2 <= pi, so that the
// feature does not depend on the numbering of the samples.
//
// Weighting (Eq. 4.2): the thesis adds distance and angle differences as if a length unit of its
// scene equalled one radian. Here distances are divided by FeatureOptions::distance_scale
// (metres that weigh as much as one radian) before they enter Eq. 4.2; the default 0.01 m makes
// 1 cm count as 1 rad, which is the thesis's choice if its unit was the centimetre (its 8.2
// radius sphere and 1.5 thresholds fit a hand-sized scene in cm).
#pragma once

#include <graspsim/planner/sampling.h>

#include <Eigen/Core>

#include <array>
#include <vector>

namespace gs {

struct FeatureOptions {
  double distance_scale = 0.01;  // m per radian in Eq. 4.2, finite > 0
};

struct FeatureSet {
  std::vector<Eigen::Vector3d> f;         // [d (m), theta1, theta2 (rad)], canonical order
  std::vector<std::array<int, 2>> pairs;  // the samples (i, j) in the stored order
  int size() const { return static_cast<int>(f.size()); }
};

// the canonical feature of one pair (d = 0 gives [0, pi/2, pi/2]). normals must be unit.
Eigen::Vector3d pair_feature(const Eigen::Vector3d& p_i, const Eigen::Vector3d& n_i,
                             const Eigen::Vector3d& p_j, const Eigen::Vector3d& n_j,
                             bool* swapped = nullptr);

// all N (N - 1) / 2 pair features of the samples (the thesis's 3 x N(N-1)/2 feature matrix)
FeatureSet compute_features(const std::vector<SurfaceSample>& samples);

// Eq. 4.2 with the distance weighting: sqrt((dd / distance_scale)^2 + dt1^2 + dt2^2)
double feature_difference(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                          const FeatureOptions& options = {});

// throws InputError when distance_scale is not finite > 0
void validate(const FeatureOptions& options);

}  // namespace gs
