// Clustering of hand poses (thesis Ch. 4, "Clustering"): the accepted alignments in k groups.
//
// The thesis ran k-means on the 16 entries of the 4x4 matrices, whose means are not rotations.
// Here the distance between two poses treats rotations as rotations:
//   D(X1, X2) = sqrt(|t1 - t2|^2 + (rotation_scale * angle(R1^T R2))^2)
// (angle in [0, pi], rotation_scale in m per rad), and each group is represented by a member,
// its medoid (the member with the least summed distance to the others), so every output is a
// valid pose. k-medoids (alternating assignment and medoid update) from a seeded k-means++
// start; the cost is the sum of distances (not squared), which a few far outliers move little.
// Outliers: poses whose distance to their max(2, min_group_size)-th nearest neighbour is more
// than 6 times the median of that distance are set aside first (k-means++ would seed groups
// on them); groups smaller than min_group_size are dissolved, their members reported as
// outliers, and the clustering is rerun without them. k = 0 chooses k automatically (the thesis's future
// work) by the best mean silhouette over k = 2..k_max.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <random>
#include <vector>

namespace gs {

struct ClusterOptions {
  int k = 4;                      // number of groups, >= 1; 0 = automatic (2..k_max)
  int k_max = 8;                  // automatic choice only, >= 2
  double rotation_scale = 0.05;   // m per rad: 0.05 makes 1 rad weigh like 5 cm (about half
                                  // the hand's length from the wrist to the palm centre)
  int max_iterations = 30;        // k-medoids iterations, >= 1
  int min_group_size = 2;         // smaller groups become outliers (1 = keep singletons)
  int max_points = 600;           // larger inputs: medoids from a seeded subset of this size,
                                  // every pose then assigned to its nearest medoid
};

struct PoseGroup {
  int medoid = -1;            // index of the representative pose in the input
  std::vector<int> members;   // input indices, medoid included
  double mean_distance = 0.0; // mean D of the members to the medoid
};

struct ClusterResult {
  std::vector<PoseGroup> groups;  // largest first (ties: smaller medoid index first)
  std::vector<int> labels;        // per input pose: its group, -1 for outliers
  std::vector<int> outliers;
  int k = 0;                      // groups found (can be below the request for few poses)
  double silhouette = 0.0;        // mean silhouette of the clustering (0 when k < 2)
};

double pose_distance(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double rotation_scale);

// throws InputError for bad options. deterministic for the same poses, options and rng state.
ClusterResult cluster_poses(const std::vector<Eigen::Isometry3d>& poses, const ClusterOptions& options,
                            std::mt19937_64& rng);

}  // namespace gs
