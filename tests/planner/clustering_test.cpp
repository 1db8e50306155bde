// tests of planner/include/graspsim/planner/clustering.h
#include <graspsim/planner/alignment.h>
#include <graspsim/planner/clustering.h>
#include <graspsim/planner/error.h>
#include <graspsim/planner/grasp_database.h>
#include <graspsim/planner/mesh_io.h>
#include <graspsim/planner/sampling.h>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <memory>

#include <numbers>
#include <random>
#include <set>
#include <string>

namespace gs {
namespace {

using Eigen::Vector3d;

Eigen::Isometry3d pose(const Vector3d& t, const Vector3d& axis, double angle) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  X.translation() = t;
  return X;
}

// four tight groups of 30 noisy poses, plus three far outliers
std::vector<Eigen::Isometry3d> four_groups(std::vector<int>* truth, bool outliers) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0.0, 1.0);
  const std::vector<Eigen::Isometry3d> centres = {
      pose(Vector3d(0, 0, 0), Vector3d(0, 0, 1), 0.0), pose(Vector3d(0.1, 0, 0), Vector3d(0, 0, 1), 2.0),
      pose(Vector3d(0, 0.1, 0), Vector3d(1, 0, 0), 1.5), pose(Vector3d(0, 0, 0), Vector3d(0, 1, 0), 3.0)};
  std::vector<Eigen::Isometry3d> out;
  for (int c = 0; c < 4; ++c) {
    for (int i = 0; i < 30; ++i) {
      const Eigen::Isometry3d n = pose(Vector3d(g(rng), g(rng), g(rng)) * 0.003, Vector3d(g(rng), g(rng), g(rng)), 0.05 * std::abs(g(rng)));
      out.push_back(centres[c] * n);
      truth->push_back(c);
    }
  }
  if (outliers) {
    for (int i = 0; i < 3; ++i) {
      out.push_back(pose(Vector3d(1.0 + i, -2.0, 0.5 * i), Vector3d(1, 1, 0), 0.7 * i));
      truth->push_back(-1);
    }
  }
  return out;
}

TEST(Clustering, RotationDistanceTreatsRotationsAsRotations) {
  const auto a = pose(Vector3d::Zero(), Vector3d(0, 0, 1), 0.1), b = pose(Vector3d::Zero(), Vector3d(0, 0, 1), -0.1);
  EXPECT_NEAR(pose_distance(a, b, 0.05), 0.05 * 0.2, 1e-12);
  // a half turn is the largest rotation distance, whatever the axis
  const auto c = pose(Vector3d::Zero(), Vector3d(1, 0, 0), std::numbers::pi);
  EXPECT_NEAR(pose_distance(Eigen::Isometry3d::Identity(), c, 1.0), std::numbers::pi, 1e-9);
  EXPECT_NEAR(pose_distance(a, pose(Vector3d(0.03, 0.04, 0), Vector3d(0, 0, 1), 0.1), 0.05), 0.05, 1e-12);
}

TEST(Clustering, FindsTheGroupsDespiteOutliersAndReturnsMembers) {
  std::vector<int> truth;
  const auto poses = four_groups(&truth, true);
  std::mt19937_64 rng(1);
  const ClusterResult r = cluster_poses(poses, {}, rng);
  ASSERT_EQ(r.k, 4);
  std::set<int> medoid_truth;
  for (const PoseGroup& g : r.groups) {
    EXPECT_EQ(g.members.size(), 30u);
    const int t = truth[static_cast<size_t>(g.medoid)];
    medoid_truth.insert(t);
    for (int m : g.members) EXPECT_EQ(truth[static_cast<size_t>(m)], t);
    // the representative is a member and a proper rotation
    EXPECT_NE(std::find(g.members.begin(), g.members.end(), g.medoid), g.members.end());
    EXPECT_NEAR(poses[static_cast<size_t>(g.medoid)].linear().determinant(), 1.0, 1e-9);
  }
  EXPECT_EQ(medoid_truth.size(), 4u);
  EXPECT_EQ(r.outliers.size(), 3u);
}

TEST(Clustering, AutomaticKAndDeterminism) {
  std::vector<int> truth;
  auto poses = four_groups(&truth, false);
  poses.resize(90);  // three groups
  ClusterOptions o;
  o.k = 0;
  std::mt19937_64 a(3), b(3);
  const ClusterResult ra = cluster_poses(poses, o, a), rb = cluster_poses(poses, o, b);
  EXPECT_EQ(ra.k, 3);
  EXPECT_GT(ra.silhouette, 0.5);
  ASSERT_EQ(ra.groups.size(), rb.groups.size());
  for (size_t i = 0; i < ra.groups.size(); ++i) EXPECT_EQ(ra.groups[i].members, rb.groups[i].members);
}

TEST(Clustering, FewPosesAndBadOptions) {
  std::mt19937_64 rng(1);
  EXPECT_EQ(cluster_poses({}, {}, rng).k, 0);
  const ClusterResult one = cluster_poses({Eigen::Isometry3d::Identity()}, {}, rng);
  EXPECT_EQ(one.k, 1);
  ClusterOptions o;
  o.rotation_scale = 0;
  EXPECT_THROW(cluster_poses({}, o, rng), InputError);
  o = {};
  o.k = -1;
  EXPECT_THROW(cluster_poses({}, o, rng), InputError);
}

// clusters the poses and expects at least two groups whose medoids are pairwise distinct poses
void expect_distinct_groups(const std::vector<Eigen::Isometry3d>& poses, std::mt19937_64& rng,
                            const std::string& what) {
  const ClusterResult r = cluster_poses(poses, {}, rng);
  ASSERT_GE(r.k, 2) << what;
  for (int i = 0; i < r.k; ++i) {
    for (int j = i + 1; j < r.k; ++j) {
      EXPECT_GT(pose_distance(poses[static_cast<size_t>(r.groups[i].medoid)], poses[static_cast<size_t>(r.groups[j].medoid)], 0.05), 0.02)
          << what;
    }
  }
}

// a YCB mesh with the database, 1000 surface samples (seed 1) and the alignment options of the
// distinct-groups tests; poses(g): the alignments of shape g
struct SampledYcb {
  HandModel hand = load_hand_model(HandSide::kRight, HandSize{});
  GraspDatabase db = load_grasp_database(default_grasp_database_path(), hand);
  TriangleMesh mesh;
  std::unique_ptr<MeshDistance> md;
  std::mt19937_64 rng{1};
  std::vector<SurfaceSample> samples;
  explicit SampledYcb(const std::string& file)
      : mesh(load_mesh(std::string(GRASPSIM_SHARED_MESHES_DIR) + "/" + file).mesh),
        md(std::make_unique<MeshDistance>(mesh)),
        samples(sample_surface(mesh, 1000, rng)) {}
  std::vector<Eigen::Isometry3d> poses(const GraspShape& g) const {
    AlignmentOptions ao;
    ao.distance_threshold = 0.010;
    std::vector<Eigen::Isometry3d> out;
    for (const Alignment& al : align_grasp(g, hand, samples, *md, ao).alignments) out.push_back(al.X_OH);
    return out;
  }
};

// on real objects the groups are different hand poses, not copies of one
TEST(Clustering, GroupsOnTheHammerAreDistinctPoses) {
  SampledYcb o("ycb_048_hammer.obj");
  const std::vector<Eigen::Isometry3d> poses = o.poses(o.db.grasps[static_cast<size_t>(o.db.find("small_diameter"))]);
  ASSERT_GE(poses.size(), 20u);
  expect_distinct_groups(poses, o.rng, "small_diameter");
}

// the YCB mug (a scan with pinch pairs, 93 mm across): the first power grasp of the database
// that aligns in at least 12 poses gives groups that are different hand poses
TEST(Clustering, GroupsOnTheMugAreDistinctPoses) {
  SampledYcb o("ycb_025_mug.obj");
  std::vector<Eigen::Isometry3d> poses;
  std::string used;
  for (const GraspShape& g : o.db.grasps) {
    if (g.kind != "power") continue;
    poses = o.poses(g);
    if (poses.size() < 12) continue;
    used = g.name;
    break;
  }
  ASSERT_FALSE(used.empty()) << "no power grasp aligns on the mug in 12 poses";
  expect_distinct_groups(poses, o.rng, used);
}

}  // namespace
}  // namespace gs
