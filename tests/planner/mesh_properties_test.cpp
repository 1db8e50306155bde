// mesh_properties on primitives with known values, on edited meshes, and on the shared meshes;
// the primitive builders themselves.
#include <graspsim/planner/error.h>
#include <graspsim/planner/mesh_io.h>
#include <graspsim/planner/mesh_primitives.h>
#include <graspsim/planner/mesh_properties.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>

namespace gs {
namespace {

using ::testing::HasSubstr;
constexpr double kPi = std::numbers::pi;

std::string shared(const std::string& name) {
  return std::string(GRASPSIM_SHARED_MESHES_DIR) + "/" + name;
}

TriangleMesh translated(TriangleMesh mesh, const Eigen::Vector3d& t) {
  for (Eigen::Vector3d& v : mesh.vertices) v += t;
  return mesh;
}

// Euler characteristic V - E + F of a closed manifold mesh, E = 3F/2
int euler(const MeshProperties& p) {
  return p.num_vertices - 3 * p.num_triangles / 2 + p.num_triangles;
}

// every primitive: closed, manifold, consistently wound outward, genus 0
void expect_closed_sphere_like(const TriangleMesh& mesh) {
  const MeshProperties p = mesh_properties(mesh);
  EXPECT_TRUE(p.closed);
  EXPECT_EQ(p.boundary_edges, 0);
  EXPECT_EQ(p.nonmanifold_edges, 0);
  EXPECT_EQ(p.misoriented_edges, 0);
  EXPECT_GT(p.signed_volume, 0.0);
  EXPECT_TRUE(p.volume_centroid_valid);
  EXPECT_EQ(euler(p), 2);
  // no triangle with (nearly) zero area
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const double a = 0.5 * (mesh.vertices[t[1]] - mesh.vertices[t[0]])
                               .cross(mesh.vertices[t[2]] - mesh.vertices[t[0]])
                               .norm();
    EXPECT_GT(a, 1e-9 * p.area);
  }
}

// ------------------------------------------------------------------ box

TEST(MeshProperties, BoxHasExactValues) {
  const TriangleMesh box = make_box(Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_EQ(box.name, "box");
  const MeshProperties p = mesh_properties(box);
  EXPECT_EQ(p.num_vertices, 8);
  EXPECT_EQ(p.num_triangles, 12);
  EXPECT_NEAR(p.signed_volume, 0.1 * 0.2 * 0.3, 1e-17);
  EXPECT_NEAR(p.area, 2.0 * (0.1 * 0.2 + 0.1 * 0.3 + 0.2 * 0.3), 1e-16);
  EXPECT_LT(p.volume_centroid.norm(), 1e-16);
  EXPECT_LT(p.area_centroid.norm(), 1e-16);
  EXPECT_TRUE(p.bbox_min.isApprox(Eigen::Vector3d(-0.05, -0.1, -0.15)));
  EXPECT_TRUE(p.bbox_max.isApprox(Eigen::Vector3d(0.05, 0.1, 0.15)));
  EXPECT_DOUBLE_EQ(p.max_extent, 0.3);
  expect_closed_sphere_like(box);
}

TEST(MeshProperties, CentroidFollowsTranslationVolumeDoesNot) {
  const TriangleMesh box = make_box(Eigen::Vector3d(0.1, 0.2, 0.3));
  const Eigen::Vector3d t(100.0, -50.0, 3.0);
  const MeshProperties p = mesh_properties(translated(box, t));
  EXPECT_NEAR(p.signed_volume, 0.006, 1e-15);
  EXPECT_TRUE((p.volume_centroid - t).isZero(1e-12));
  EXPECT_TRUE((p.area_centroid - t).isZero(1e-12));
  EXPECT_NEAR(p.max_extent, 0.3, 1e-12);
}

TEST(MeshProperties, OffCentreBoxCentroid) {
  // an L-shaped solid from two boxes sharing no vertices: centroid is the volume-weighted mean
  TriangleMesh a = translated(make_box(Eigen::Vector3d(2, 1, 1)), Eigen::Vector3d(1, 0.5, 0.5));
  const TriangleMesh b =
      translated(make_box(Eigen::Vector3d(1, 1, 1)), Eigen::Vector3d(0.5, 1.5, 0.5));
  const int offset = static_cast<int>(a.vertices.size());
  for (const Eigen::Vector3d& v : b.vertices) a.vertices.push_back(v);
  for (const Eigen::Vector3i& t : b.triangles)
    a.triangles.push_back(t + Eigen::Vector3i::Constant(offset));
  const MeshProperties p = mesh_properties(a);
  EXPECT_TRUE(p.closed);
  EXPECT_NEAR(p.signed_volume, 3.0, 1e-12);
  const Eigen::Vector3d expected =
      (2.0 * Eigen::Vector3d(1, 0.5, 0.5) + 1.0 * Eigen::Vector3d(0.5, 1.5, 0.5)) / 3.0;
  EXPECT_TRUE((p.volume_centroid - expected).isZero(1e-12));
}

TEST(MeshProperties, InvertedBoxHasNegativeVolume) {
  TriangleMesh box = make_box(Eigen::Vector3d(1, 1, 1));
  for (Eigen::Vector3i& t : box.triangles) std::swap(t[1], t[2]);
  const MeshProperties p = mesh_properties(box);
  EXPECT_TRUE(p.closed);
  EXPECT_EQ(p.misoriented_edges, 0);  // consistently (inward) wound
  EXPECT_NEAR(p.signed_volume, -1.0, 1e-12);
  // the centroid does not depend on the sign
  EXPECT_LT(p.volume_centroid.norm(), 1e-12);
}

TEST(MeshProperties, OneFlippedTriangleGivesThreeMisorientedEdges) {
  TriangleMesh box = make_box(Eigen::Vector3d(1, 1, 1));
  std::swap(box.triangles[3][1], box.triangles[3][2]);
  const MeshProperties p = mesh_properties(box);
  EXPECT_TRUE(p.closed);
  EXPECT_EQ(p.misoriented_edges, 3);
}

TEST(MeshProperties, OpenBoxHasBoundaryEdges) {
  TriangleMesh box = make_box(Eigen::Vector3d(1, 2, 3));
  box.triangles.erase(box.triangles.begin(), box.triangles.begin() + 2);  // one whole face
  const MeshProperties p = mesh_properties(box);
  EXPECT_FALSE(p.closed);
  EXPECT_EQ(p.boundary_edges, 4);
  EXPECT_EQ(p.nonmanifold_edges, 0);
  EXPECT_FALSE(p.volume_centroid_valid);
  EXPECT_EQ(p.volume_centroid, p.area_centroid);  // documented fallback
  // five faces of the 1 x 2 x 3 box remain: area 22 - 6 (the missing 2 x 3 face)
  EXPECT_NEAR(p.area, 16.0, 1e-12);

  TriangleMesh one_missing = make_box(Eigen::Vector3d(1, 1, 1));
  one_missing.triangles.pop_back();
  EXPECT_EQ(mesh_properties(one_missing).boundary_edges, 3);
}

TEST(MeshProperties, FinAddsANonManifoldEdge) {
  TriangleMesh box = make_box(Eigen::Vector3d(1, 1, 1));
  // a fin on an existing edge: that edge is used three times, the fin's other two edges once
  const Eigen::Vector3i& t = box.triangles[0];
  const int tip = static_cast<int>(box.vertices.size());
  box.vertices.emplace_back(5.0, 5.0, 5.0);
  box.triangles.emplace_back(t[0], t[1], tip);
  const MeshProperties p = mesh_properties(box);
  EXPECT_EQ(p.nonmanifold_edges, 1);
  EXPECT_EQ(p.boundary_edges, 2);
  EXPECT_FALSE(p.closed);
}

TEST(MeshProperties, CoincidentVerticesAreNotWelded) {
  // duplicate one vertex position under a new index and use it in one triangle: by index the
  // mesh now has boundary edges, although no position changed
  TriangleMesh box = make_box(Eigen::Vector3d(1, 1, 1));
  const int copy = static_cast<int>(box.vertices.size());
  box.vertices.push_back(box.vertices[box.triangles[0][0]]);
  box.triangles[0][0] = copy;
  const MeshProperties p = mesh_properties(box);
  EXPECT_EQ(p.num_vertices, 9);
  EXPECT_EQ(p.boundary_edges, 4);
  EXPECT_NEAR(p.signed_volume, 1.0, 1e-12);
}

TEST(MeshProperties, EmptyAndRepeatedIndexMeshes) {
  const MeshProperties empty = mesh_properties(TriangleMesh{});
  EXPECT_EQ(empty.num_vertices, 0);
  EXPECT_FALSE(empty.closed);
  EXPECT_EQ(empty.area, 0.0);

  TriangleMesh sliver;
  sliver.vertices = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 2, 3)};
  sliver.triangles = {Eigen::Vector3i(0, 0, 1)};
  const MeshProperties p = mesh_properties(sliver);
  EXPECT_EQ(p.boundary_edges, 0);  // edge 0-1 is used twice by the same triangle, 0-0 skipped
  EXPECT_EQ(p.area, 0.0);
  EXPECT_TRUE(p.area_centroid.isApprox(Eigen::Vector3d(0.5, 1.0, 1.5)));  // vertex mean
  EXPECT_FALSE(p.volume_centroid_valid);
}

// ------------------------------------------------------------------ sphere, cylinder, capsule

TEST(MeshPrimitives, IcosphereApproximatesTheBall) {
  const double r = 0.05;
  for (int s = 0; s <= 4; ++s) {
    SCOPED_TRACE(s);
    const TriangleMesh sphere = make_sphere(r, s);
    expect_closed_sphere_like(sphere);
    const MeshProperties p = mesh_properties(sphere);
    EXPECT_EQ(p.num_triangles, 20 << (2 * s));
    for (const Eigen::Vector3d& v : sphere.vertices) EXPECT_NEAR(v.norm(), r, 1e-15);
    // inscribed: below the ball, converging to it
    const double ball = 4.0 / 3.0 * kPi * r * r * r;
    EXPECT_LT(p.signed_volume, ball);
    EXPECT_LT(p.area, 4.0 * kPi * r * r);
    EXPECT_LT(p.volume_centroid.norm(), 1e-15);
  }
  // icosahedron volume (5/12)(3+sqrt5) a^3 with edge a = r / sin(2 pi / 5)
  const double a = r / std::sin(2.0 * kPi / 5.0);
  EXPECT_NEAR(mesh_properties(make_sphere(r, 0)).signed_volume,
              5.0 / 12.0 * (3.0 + std::sqrt(5.0)) * a * a * a, 1e-15);
  // three subdivisions are within 1 % of the ball
  EXPECT_NEAR(mesh_properties(make_sphere(r, 3)).signed_volume / (4.0 / 3.0 * kPi * r * r * r), 1.0,
              0.01);
}

TEST(MeshPrimitives, CylinderIsAnExactPrism) {
  const double r = 0.03, h = 0.12;
  const int n = 24;
  const TriangleMesh cyl = translated(make_cylinder(r, h, n), Eigen::Vector3d(0.2, 0.3, 0.4));
  expect_closed_sphere_like(cyl);
  const MeshProperties p = mesh_properties(cyl);
  EXPECT_EQ(p.num_vertices, 2 * n + 2);
  EXPECT_EQ(p.num_triangles, 4 * n);
  // regular n-gon of circumradius r: area (n/2) r^2 sin(2 pi/n), side 2 r sin(pi/n)
  const double polygon = 0.5 * n * r * r * std::sin(2.0 * kPi / n);
  const double side = 2.0 * r * std::sin(kPi / n);
  EXPECT_NEAR(p.signed_volume, polygon * h, 1e-15);
  EXPECT_NEAR(p.area, 2.0 * polygon + n * side * h, 1e-14);
  EXPECT_TRUE((p.volume_centroid - Eigen::Vector3d(0.2, 0.3, 0.4)).isZero(1e-14));
  EXPECT_NEAR(p.bbox_max.z() - p.bbox_min.z(), h, 1e-15);
}

TEST(MeshPrimitives, CapsuleApproximatesItsIdealVolume) {
  const double r = 0.02, length = 0.08;
  const TriangleMesh cap = make_capsule(r, length, 32, 8);
  expect_closed_sphere_like(cap);
  const MeshProperties p = mesh_properties(cap);
  const double ideal = kPi * r * r * length + 4.0 / 3.0 * kPi * r * r * r;
  EXPECT_LT(p.signed_volume, ideal);
  EXPECT_NEAR(p.signed_volume / ideal, 1.0, 0.02);
  EXPECT_NEAR(p.max_extent, length + 2.0 * r, 1e-15);
  EXPECT_LT(p.volume_centroid.norm(), 1e-15);
  for (const Eigen::Vector3d& v : cap.vertices) {
    const double z = std::clamp(v.z(), -0.5 * length, 0.5 * length);
    EXPECT_NEAR((v - Eigen::Vector3d(0, 0, z)).norm(), r, 1e-15);  // on the ideal surface
  }
  // length 0 is a UV sphere (one shared equator ring)
  const TriangleMesh ball = make_capsule(r, 0.0, 16, 4);
  expect_closed_sphere_like(ball);
  EXPECT_NEAR(mesh_properties(ball).max_extent, 2.0 * r, 1e-15);
}

TEST(MeshPrimitives, RejectBadSizes) {
  EXPECT_THROW(make_box(Eigen::Vector3d(1, 0, 1)), InputError);
  EXPECT_THROW(make_box(Eigen::Vector3d(1, std::nan(""), 1)), InputError);
  EXPECT_THROW(make_sphere(-1.0), InputError);
  EXPECT_THROW(make_sphere(1.0, 8), InputError);
  EXPECT_THROW(make_cylinder(1.0, 0.0), InputError);
  EXPECT_THROW(make_cylinder(1.0, 1.0, 2), InputError);
  EXPECT_THROW(make_capsule(1.0, -0.1), InputError);
  EXPECT_THROW(make_capsule(1.0, 1.0, 8, 0), InputError);
  try {
    make_sphere(-0.5);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("make_sphere: radius '-0.5' must be finite and > 0"));
  }
}

// ------------------------------------------------------------------ shared meshes

TEST(MeshPropertiesShared, ClosedExceptTheMugAndOutwardNormals) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(GRASPSIM_SHARED_MESHES_DIR)) {
    if (entry.path().extension() != ".obj") continue;
    ++count;
    const std::string file = entry.path().filename().string();
    SCOPED_TRACE(file);
    const MeshProperties p = mesh_properties(load_mesh(entry.path().string()).mesh);
    EXPECT_EQ(p.nonmanifold_edges, 0);
    EXPECT_EQ(p.misoriented_edges, 0);
    if (file == "bullet_mug.obj") {
      EXPECT_FALSE(p.closed);
      EXPECT_EQ(p.boundary_edges, 24);
      EXPECT_FALSE(p.volume_centroid_valid);
      EXPECT_EQ(p.volume_centroid, p.area_centroid);
    } else {
      EXPECT_TRUE(p.closed);
      EXPECT_GT(p.signed_volume, 0.0);  // README: normals of every closed mesh point outward
      EXPECT_TRUE(p.volume_centroid_valid);
      // the solid's centre lies inside its bbox
      EXPECT_TRUE((p.volume_centroid.array() > p.bbox_min.array()).all());
      EXPECT_TRUE((p.volume_centroid.array() < p.bbox_max.array()).all());
    }
    if (file.rfind("ycb_", 0) == 0) {
      // hand-sized scans in metres: volume below the bbox volume, above a tenth of a cm^3
      EXPECT_LT(p.signed_volume, (p.bbox_max - p.bbox_min).prod());
      EXPECT_GT(p.signed_volume, 1e-7);
    }
  }
  EXPECT_EQ(count, 27);
}

TEST(MeshPropertiesShared, SoupCanVolumeIsPlausible) {
  // YCB 005 tomato soup can: bbox 6.8 cm across and 10.2 cm tall (README table); the rims
  // stick out, so the body is a little smaller than the bbox cylinder (measured: 0.86)
  const MeshProperties p = mesh_properties(load_mesh(shared("ycb_005_tomato_soup_can.obj")).mesh);
  const double cylinder = kPi * 0.034 * 0.034 * 0.102;
  EXPECT_GT(p.signed_volume / cylinder, 0.8);
  EXPECT_LT(p.signed_volume / cylinder, 1.0);
  // and its centre sits on the can's axis, near the bbox centre
  const Eigen::Vector3d mid = 0.5 * (p.bbox_min + p.bbox_max);
  EXPECT_LT((p.volume_centroid - mid).norm(), 0.005);
}

TEST(MeshPropertiesShared, CentroidIsTranslationInvariant) {
  const TriangleMesh mug = load_mesh(shared("ycb_025_mug.obj")).mesh;
  const MeshProperties p0 = mesh_properties(mug);
  const Eigen::Vector3d t(1.5, -2.0, 30.0);
  const MeshProperties p1 = mesh_properties(translated(mug, t));
  EXPECT_NEAR(p1.signed_volume, p0.signed_volume, 1e-9 * p0.signed_volume);
  EXPECT_TRUE((p1.volume_centroid - (p0.volume_centroid + t)).isZero(1e-9));
  EXPECT_TRUE((p1.area_centroid - (p0.area_centroid + t)).isZero(1e-9));
  EXPECT_NEAR(p1.area, p0.area, 1e-9 * p0.area);
}

}  // namespace
}  // namespace gs
