// tests of planner/include/graspsim/planner/mesh_distance.h
#include <graspsim/planner/error.h>
#include <graspsim/planner/mesh_distance.h>
#include <graspsim/planner/mesh_io.h>
#include <graspsim/planner/mesh_primitives.h>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
#include <future>
#include <map>
#include <random>
#include <string>
#include <thread>
#include <tuple>

namespace gs {
namespace {

using Eigen::Vector3d;

std::string shared_mesh(const std::string& name) {
  return std::string(GRASPSIM_SHARED_MESHES_DIR) + "/" + name;
}

// reference: the closest point over every triangle by brute force (barycentric projection
// plus the three edges, independent of the library's region code)
double brute_distance(const TriangleMesh& m, const Vector3d& p) {
  auto seg = [&](const Vector3d& a, const Vector3d& b) {
    const Vector3d e = b - a;
    const double l2 = e.squaredNorm();
    const double t = l2 > 0 ? std::clamp((p - a).dot(e) / l2, 0.0, 1.0) : 0.0;
    return (a + t * e - p).norm();
  };
  double best = 1e300;
  for (const auto& t : m.triangles) {
    const Vector3d& a = m.vertices[t[0]];
    const Vector3d& b = m.vertices[t[1]];
    const Vector3d& c = m.vertices[t[2]];
    const Vector3d n = (b - a).cross(c - a);
    if (n.squaredNorm() > 0) {
      const Vector3d nn = n.normalized();
      const Vector3d q = p - nn * (p - a).dot(nn);
      // inside test by same-side edge normals
      const bool in = (b - a).cross(q - a).dot(n) >= 0 && (c - b).cross(q - b).dot(n) >= 0 &&
                      (a - c).cross(q - c).dot(n) >= 0;
      if (in) best = std::min(best, (q - p).norm());
    }
    best = std::min({best, seg(a, b), seg(b, c), seg(c, a)});
  }
  return best;
}

TEST(MeshDistance, BoxDistancesAndSigns) {
  const TriangleMesh box = make_box(Vector3d(0.2, 0.1, 0.06));
  const MeshDistance md(box);
  EXPECT_TRUE(md.closed());
  // outside a face
  auto r = md.query(Vector3d(0.15, 0.0, 0.0));
  EXPECT_NEAR(r.distance, 0.05, 1e-12);
  EXPECT_FALSE(r.inside);
  EXPECT_NEAR(r.signed_distance, 0.05, 1e-12);
  EXPECT_NEAR((r.closest - Vector3d(0.1, 0, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(r.normal.dot(Vector3d::UnitX()), 1.0, 1e-12);
  // inside, nearest the z faces (half thickness 0.03)
  r = md.query(Vector3d(0.01, 0.02, 0.01));
  EXPECT_TRUE(r.inside);
  EXPECT_NEAR(r.signed_distance, -0.02, 1e-12);
  EXPECT_NEAR(r.normal.z(), 1.0, 1e-12);
  // outside a corner: distance to the vertex, normal points out of the corner
  r = md.query(Vector3d(0.2, 0.1, 0.06));
  EXPECT_NEAR(r.distance, Vector3d(0.1, 0.05, 0.03).norm(), 1e-12);
  EXPECT_GT(r.normal.x(), 0.3);
  EXPECT_GT(r.normal.y(), 0.3);
  EXPECT_GT(r.normal.z(), 0.3);
  EXPECT_FALSE(md.inside(Vector3d(0.2, 0.1, 0.06)));
  EXPECT_TRUE(md.inside(Vector3d(0.0, 0.0, 0.0)));
  // an axis-aligned point on a diagonal of a face (ray tests must not be fooled by edges)
  EXPECT_TRUE(md.inside(Vector3d(0.05, 0.025, 0.0)));
  EXPECT_FALSE(md.inside(Vector3d(0.3, 0.15, 0.0)));
}

TEST(MeshDistance, SphereSignedDistanceMatchesRadius) {
  const double radius = 0.04;
  const TriangleMesh s = make_sphere(radius, 4);
  const MeshDistance md(s);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> u(0.0, 0.1);
  for (int i = 0; i < 300; ++i) {
    const Vector3d dir = Vector3d(g(rng), g(rng), g(rng)).normalized();
    const double rho = u(rng);
    const auto r = md.query(rho * dir);
    // inscribed icosphere (level 4): the facets sit at most ~0.1% of r inside the sphere
    EXPECT_NEAR(r.signed_distance, rho - radius, 1e-4) << "rho " << rho;
    EXPECT_EQ(r.inside, rho < radius - 1e-4 ? true : (rho > radius ? false : r.inside));
  }
}

TEST(MeshDistance, MatchesBruteForceOnARealScan) {
  const TriangleMesh mug = load_mesh(shared_mesh("ycb_025_mug.obj")).mesh;
  const MeshDistance md(mug);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-0.09, 0.09);
  for (int i = 0; i < 60; ++i) {
    const Vector3d p(u(rng), u(rng), u(rng) + 0.04);
    const auto r = md.query(p);
    EXPECT_NEAR(r.distance, brute_distance(mug, p), 1e-12);
    EXPECT_NEAR((r.closest - p).norm(), r.distance, 1e-12);
    EXPECT_NEAR(md.distance(p), r.distance, 1e-15);
  }
}

TEST(MeshDistance, UpperBoundStopsEarly) {
  const MeshDistance md(make_box(Vector3d(0.1, 0.1, 0.1)));
  EXPECT_NEAR(md.distance(Vector3d(0.1, 0, 0), 1.0), 0.05, 1e-12);
  EXPECT_GT(md.distance(Vector3d(0.1, 0, 0), 0.01), 0.01);
}

// points just off the surface of a scan along the face normals: outside at +0.5 mm, inside at
// -0.2 mm, including the faces around the scan's pinch vertex pairs
TEST(MeshDistance, InsideTestOnScansWithPinchPairs) {
  for (const char* name : {"ycb_025_mug.obj", "ycb_005_tomato_soup_can.obj", "bullet_cup.obj"}) {
    const TriangleMesh m = load_mesh(shared_mesh(name)).mesh;
    const MeshDistance md(m);
    ASSERT_TRUE(md.closed()) << name;
    // the pinch pairs: distinct vertices at one position
    std::map<std::tuple<double, double, double>, int> seen;
    std::vector<int> pinch;
    for (int i = 0; i < static_cast<int>(m.vertices.size()); ++i) {
      const auto key = std::make_tuple(m.vertices[i].x(), m.vertices[i].y(), m.vertices[i].z());
      auto it = seen.find(key);
      if (it != seen.end()) {
        pinch.push_back(i);
        pinch.push_back(it->second);
      } else {
        seen[key] = i;
      }
    }
    EXPECT_FALSE(pinch.empty()) << name;
    std::vector<int> faces;
    for (int f = 0; f < static_cast<int>(m.triangles.size()); ++f) {
      for (int k = 0; k < 3; ++k) {
        if (std::find(pinch.begin(), pinch.end(), m.triangles[f][k]) != pinch.end()) faces.push_back(f);
      }
    }
    for (int f = 0; f < static_cast<int>(m.triangles.size()); f += 97) faces.push_back(f);
    int checked = 0, wrong = 0, pinch_checked = 0;
    const size_t num_pinch_faces = faces.size() - (m.triangles.size() + 96) / 97;
    for (size_t fi = 0; fi < faces.size(); ++fi) {
      const int f = faces[fi];
      const auto& t = m.triangles[f];
      const Vector3d a = m.vertices[t[0]], b = m.vertices[t[1]], c = m.vertices[t[2]];
      const Vector3d n = (b - a).cross(c - a);
      // slivers far smaller than the offsets (some are wound against their neighbours in the
      // scans) say nothing about the side of the surface
      if (n.norm() < 1e-8) continue;
      // the face centroid, and a point one third of the way to a pinch corner
      for (const Vector3d& base : {Vector3d((a + b + c) / 3.0), Vector3d((2 * a + b + c) / 4.0)}) {
        const Vector3d nn = n.normalized();
        const Vector3d out = base + 5e-4 * nn, in = base - 2e-4 * nn;
        // skip spots where another sheet of the scan is closer than the offset
        if (md.distance(out) < 4.9e-4 || md.distance(in) < 1.9e-4) continue;
        ++checked;
        if (fi < num_pinch_faces) ++pinch_checked;
        if (md.inside(out) || !md.inside(in)) ++wrong;
        if (md.query(out).inside || !md.query(in).inside) ++wrong;
      }
    }
    EXPECT_GT(checked, 50) << name;
    EXPECT_GT(pinch_checked, 0) << name;
    EXPECT_EQ(wrong, 0) << name << ": " << wrong << " wrong of " << checked;
  }
}

// two overlapping closed boxes in one mesh (not a manifold union): the overlap is inside,
// though the closest surface there belongs to the other box's faces seen from its inside
TEST(MeshDistance, OverlappingClosedPartsCountAsInside) {
  TriangleMesh a = make_box(Vector3d(0.1, 0.1, 0.1));
  const TriangleMesh b = make_box(Vector3d(0.1, 0.1, 0.1));
  const int off = static_cast<int>(a.vertices.size());
  for (const auto& v : b.vertices) a.vertices.push_back(v + Vector3d(0.06, 0.0, 0.0));
  for (const auto& t : b.triangles) a.triangles.push_back(t + Eigen::Vector3i::Constant(off));
  const MeshDistance md(a);
  EXPECT_TRUE(md.inside(Vector3d(0.03, 0.0, 0.0)));   // in both
  EXPECT_TRUE(md.inside(Vector3d(0.012, 0.0, 0.0)));  // in both, nearest b's left face
  EXPECT_TRUE(md.inside(Vector3d(0.1, 0.0, 0.0)));    // in b only
  EXPECT_FALSE(md.inside(Vector3d(0.2, 0.0, 0.0)));
}

TEST(MeshDistance, OpenMeshHasNoInside) {
  const TriangleMesh open = load_mesh(std::string(GRASPSIM_TEST_DATA_DIR) + "/meshes/open_box.obj").mesh;
  const MeshDistance md(open);
  EXPECT_FALSE(md.closed());
  const auto r = md.query(Vector3d(0.0, 0.0, 0.0));
  EXPECT_FALSE(r.inside);
  EXPECT_GE(r.signed_distance, 0.0);
  EXPECT_FALSE(md.inside(Vector3d(0.0, 0.0, 0.0)));
  EXPECT_NEAR(r.distance, brute_distance(open, Vector3d::Zero()), 1e-12);
}

TEST(MeshDistance, EmptyMeshIsAnInputError) {
  TriangleMesh m;
  m.name = "empty";
  EXPECT_THROW(MeshDistance{m}, InputError);
  m.vertices = {Vector3d::Zero(), Vector3d::UnitX(), Vector3d::UnitY()};
  m.triangles = {Eigen::Vector3i(0, 1, 5)};
  EXPECT_THROW(MeshDistance{m}, InputError);
}

TEST(MeshDistance, MoveKeepsTheQuery) {
  MeshDistance md(make_box(Vector3d(0.1, 0.1, 0.1)));
  MeshDistance moved(std::move(md));
  EXPECT_NEAR(moved.query(Vector3d(0.1, 0, 0)).distance, 0.05, 1e-12);
}

// the shared cache: one structure per mesh content (whatever the name or the copy), rebuilt
// for other content, answering as a fresh one; safe from several threads
TEST(MeshDistance, SharedCacheGivesOneStructurePerMeshContent) {
  TriangleMesh box = make_box(Vector3d(0.2, 0.1, 0.06));
  box.name = "box a";
  TriangleMesh copy = box;
  copy.name = "box b";
  const auto a = shared_mesh_distance(box);
  const auto b = shared_mesh_distance(copy);
  EXPECT_EQ(a.get(), b.get());
  // one vertex moved by 1e-12 m is another mesh
  TriangleMesh moved = box;
  moved.vertices[3].x() += 1e-12;
  const auto c = shared_mesh_distance(moved);
  EXPECT_NE(a.get(), c.get());
  // the same answers as a structure of its own
  const MeshDistance fresh(box);
  for (const Vector3d& p : {Vector3d(0.3, 0.0, 0.0), Vector3d(0.01, 0.02, 0.0), Vector3d(-0.1, 0.2, 0.1)}) {
    EXPECT_EQ(a->query(p).signed_distance, fresh.query(p).signed_distance);
    EXPECT_EQ(a->query(p).triangle, fresh.query(p).triangle);
  }
  // four other meshes push it out: a new one is built (the old one lives while it is held)
  for (int i = 1; i <= 4; ++i) shared_mesh_distance(make_sphere(0.01 * i, 2));
  const auto d = shared_mesh_distance(box);
  EXPECT_NE(a.get(), d.get());
  EXPECT_EQ(d.get(), shared_mesh_distance(copy).get());
  // threads asking at once get one structure
  const TriangleMesh s = make_sphere(0.07, 3);
  std::shared_ptr<const MeshDistance> t1, t2;
  std::thread x([&] { t1 = shared_mesh_distance(s); });
  std::thread y([&] { t2 = shared_mesh_distance(s); });
  x.join();
  y.join();
  EXPECT_EQ(t1.get(), t2.get());
  EXPECT_THROW(shared_mesh_distance(TriangleMesh{}), InputError);
}

TEST(MeshDistance, AsyncBuildIsTheSharedStructurePrepared) {
  // built on another thread while this one works: the cache's structure, with the same answers
  // as one built in place (the grid and voxel queries included)
  const TriangleMesh capsule = make_capsule(0.03, 0.09, 24, 8);
  std::future<std::shared_ptr<const MeshDistance>> pending = shared_mesh_distance_async(capsule);
  const MeshDistance fresh(capsule);
  const std::shared_ptr<const MeshDistance> got = pending.get();
  EXPECT_EQ(got.get(), shared_mesh_distance(capsule).get());
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-0.08, 0.08);
  for (int i = 0; i < 200; ++i) {
    const Vector3d p(u(rng), u(rng), 0.5 * u(rng));
    EXPECT_EQ(got->query(p).signed_distance, fresh.query(p).signed_distance);
    EXPECT_EQ(got->inside(p), fresh.inside(p));
    EXPECT_EQ(got->distance_bounds(p).lower, fresh.distance_bounds(p).lower);
  }
  // a bad mesh: get() rethrows the build's InputError
  const TriangleMesh empty;
  std::future<std::shared_ptr<const MeshDistance>> bad = shared_mesh_distance_async(empty);
  EXPECT_THROW(bad.get(), InputError);
}

}  // namespace
}  // namespace gs
