// Shape matching by nearest features (thesis Eq. 4.2-4.3) with a nanoflann kd-tree.
#include <graspsim/planner/shape_matching.h>

#include <graspsim/planner/error.h>

#include <nanoflann.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

namespace gs {

namespace {

// the scaled features [d / distance_scale, theta1, theta2] as a nanoflann dataset
struct ScaledCloud {
  std::vector<std::array<double, 3>> pts;
  size_t kdtree_get_point_count() const { return pts.size(); }
  double kdtree_get_pt(size_t i, size_t dim) const { return pts[i][dim]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const { return false; }
};

using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, ScaledCloud>,
                                                 ScaledCloud, 3, uint32_t>;

}  // namespace

struct ObjectFeatureIndex::Impl {
  FeatureOptions options;
  FeatureSet features;
  ScaledCloud cloud;
  std::unique_ptr<Tree> tree;
  int num_samples = 0;
};

ObjectFeatureIndex::ObjectFeatureIndex(const std::vector<SurfaceSample>& samples,
                                       const FeatureOptions& options)
    : impl_(std::make_unique<Impl>()) {
  validate(options);
  if (samples.size() < 2) {
    throw InputError("shape matching needs at least 2 object samples, got " + std::to_string(samples.size()));
  }
  Impl& m = *impl_;
  m.options = options;
  m.num_samples = static_cast<int>(samples.size());
  m.features = compute_features(samples);
  m.cloud.pts.resize(m.features.f.size());
  const double inv = 1.0 / options.distance_scale;
  for (size_t i = 0; i < m.features.f.size(); ++i) {
    const Eigen::Vector3d& f = m.features.f[i];
    m.cloud.pts[i] = {f[0] * inv, f[1], f[2]};
  }
  m.tree = std::make_unique<Tree>(3, m.cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16));
}

ObjectFeatureIndex::~ObjectFeatureIndex() = default;
ObjectFeatureIndex::ObjectFeatureIndex(ObjectFeatureIndex&&) noexcept = default;
ObjectFeatureIndex& ObjectFeatureIndex::operator=(ObjectFeatureIndex&&) noexcept = default;

const FeatureSet& ObjectFeatureIndex::features() const { return impl_->features; }
const FeatureOptions& ObjectFeatureIndex::options() const { return impl_->options; }
int ObjectFeatureIndex::num_samples() const { return impl_->num_samples; }

double ObjectFeatureIndex::nearest(const Eigen::Vector3d& f, int* index) const {
  const double q[3] = {f[0] / impl_->options.distance_scale, f[1], f[2]};
  uint32_t idx = 0;
  double d2 = 0.0;
  nanoflann::KNNResultSet<double, uint32_t> result(1);
  result.init(&idx, &d2);
  impl_->tree->findNeighbors(result, q, nanoflann::SearchParams());
  if (index != nullptr) *index = static_cast<int>(idx);
  return std::sqrt(d2);
}

double dissimilarity(const FeatureSet& hand, const ObjectFeatureIndex& object) {
  double sum = 0.0;
  for (const Eigen::Vector3d& f : hand.f) sum += object.nearest(f);
  return sum;
}

std::vector<GraspMatch> rank_grasps(const GraspDatabase& db, const ObjectFeatureIndex& object,
                                    const MatchOptions& options) {
  if (!std::isfinite(options.missing_contact_cost) || options.missing_contact_cost < 0.0) {
    throw InputError("match option missing_contact_cost must be finite and >= 0, got " +
                     std::to_string(options.missing_contact_cost));
  }
  if (db.grasps.empty()) throw InputError("grasp database '" + db.path + "' is empty");
  size_t max_contacts = 1;
  for (const GraspShape& g : db.grasps) max_contacts = std::max(max_contacts, g.samples_H.size());
  std::vector<GraspMatch> out;
  for (size_t i = 0; i < db.grasps.size(); ++i) {
    const GraspShape& g = db.grasps[i];
    GraspMatch m;
    m.grasp = static_cast<int>(i);
    m.name = g.name;
    m.features = g.features.size();
    m.dissimilarity = dissimilarity(g.features, object);
    m.mean_difference = m.features > 0 ? m.dissimilarity / m.features : 0.0;
    m.contacts = static_cast<int>(g.samples_H.size());
    m.score = m.mean_difference + options.missing_contact_cost *
                                      (1.0 - static_cast<double>(m.contacts) / static_cast<double>(max_contacts));
    out.push_back(m);
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const GraspMatch& a, const GraspMatch& b) { return a.score < b.score; });
  return out;
}

}  // namespace gs
