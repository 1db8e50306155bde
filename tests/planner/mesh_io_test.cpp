// load_mesh: good files in every format, every kind of bad input, the shared real meshes.
#include <graspsim/planner/error.h>
#include <graspsim/planner/mesh_io.h>
#include <graspsim/planner/mesh_properties.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <string>
#include <vector>

namespace gs {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;

std::string data(const std::string& name) {
  return std::string(GRASPSIM_TEST_DATA_DIR) + "/meshes/" + name;
}

std::string shared(const std::string& name) {
  return std::string(GRASPSIM_SHARED_MESHES_DIR) + "/" + name;
}

// scratch directory for files written by a test
fs::path out_dir() {
  const char* env = std::getenv("GRASPSIM_TEST_OUT");
  fs::path dir = env && *env ? fs::path(env) : fs::temp_directory_path() / "graspsim_test_out";
  dir /= "mesh_io";
  fs::create_directories(dir);
  return dir;
}

// the InputError message of loading path, or a test failure if it loads
std::string load_error(const std::string& path, const MeshLoadOptions& options = {}) {
  try {
    load_mesh(path, options);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an InputError for " << path;
  return "";
}

// true when some warning contains text
bool has_warning(const MeshLoadResult& r, const std::string& text) {
  for (const std::string& w : r.warnings) {
    if (w.find(text) != std::string::npos) return true;
  }
  return false;
}

std::string all_warnings(const MeshLoadResult& r) {
  std::string s;
  for (const std::string& w : r.warnings) s += "\n  " + w;
  return s.empty() ? "(none)" : s;
}

// the unit cube checks every good cube file must pass
void expect_unit_cube(const MeshLoadResult& r, const std::string& name) {
  SCOPED_TRACE(name);
  EXPECT_EQ(r.mesh.name, name);
  EXPECT_EQ(r.mesh.vertices.size(), 8u);
  EXPECT_EQ(r.mesh.triangles.size(), 12u);
  EXPECT_TRUE(r.warnings.empty()) << all_warnings(r);
  const MeshProperties p = mesh_properties(r.mesh);
  EXPECT_TRUE(p.closed);
  EXPECT_EQ(p.nonmanifold_edges, 0);
  EXPECT_EQ(p.misoriented_edges, 0);
  EXPECT_NEAR(p.signed_volume, 1.0, 1e-12);
  EXPECT_NEAR(p.area, 6.0, 1e-12);
  EXPECT_TRUE(p.volume_centroid.isApprox(Eigen::Vector3d(0.5, 0.5, 0.5), 1e-12));
}

// ------------------------------------------------------------------ binary STL writer

struct StlTriangle {
  float v[3][3];
};

// writes a binary STL; header80 is padded with spaces; count_override replaces the count
void write_binary_stl(const fs::path& path, const std::string& header80,
                      const std::vector<StlTriangle>& tris, std::int64_t count_override = -1,
                      std::size_t drop_tail_bytes = 0) {
  std::string bytes(80, ' ');
  std::memcpy(bytes.data(), header80.data(), std::min<std::size_t>(80, header80.size()));
  const auto n = static_cast<std::uint32_t>(count_override >= 0 ? count_override : tris.size());
  for (int k = 0; k < 4; ++k) bytes.push_back(static_cast<char>((n >> (8 * k)) & 0xff));
  auto put_float = [&](float f) {
    std::uint32_t u = 0;
    std::memcpy(&u, &f, 4);
    for (int k = 0; k < 4; ++k) bytes.push_back(static_cast<char>((u >> (8 * k)) & 0xff));
  };
  for (const StlTriangle& t : tris) {
    for (int k = 0; k < 3; ++k) put_float(0.0f);  // normal: ignored by the loader
    for (const auto& v : t.v) {
      for (float c : v) put_float(c);
    }
    bytes.push_back(0);
    bytes.push_back(0);
  }
  bytes.resize(bytes.size() - drop_tail_bytes);
  std::ofstream(path, std::ios::binary)
      .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// the 12 outward triangles of the unit cube
std::vector<StlTriangle> cube_triangles() {
  const float V[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                         {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  const int Q[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                       {3, 7, 6, 2}, {0, 4, 7, 3}, {1, 2, 6, 5}};
  std::vector<StlTriangle> out;
  for (const auto& q : Q) {
    const int tri[2][3] = {{q[0], q[1], q[2]}, {q[0], q[2], q[3]}};
    for (const auto& t : tri) {
      StlTriangle s;
      for (int j = 0; j < 3; ++j) {
        for (int k = 0; k < 3; ++k) s.v[j][k] = V[t[j]][k];
      }
      out.push_back(s);
    }
  }
  return out;
}

// ------------------------------------------------------------------ good files

TEST(MeshIo, ObjCubeWithAllFaceTokenFormsAndIgnoredStatements) {
  const MeshLoadResult r = load_mesh(data("cube.obj"));
  expect_unit_cube(r, "cube");
  // fan triangulation of the first quad "1 4 3 2" (0-based 0 3 2 1)
  EXPECT_EQ(r.mesh.triangles[0], Eigen::Vector3i(0, 3, 2));
  EXPECT_EQ(r.mesh.triangles[1], Eigen::Vector3i(0, 2, 1));
  EXPECT_EQ(r.mesh.vertices[6], Eigen::Vector3d(1, 1, 1));
}

TEST(MeshIo, ObjNegativeIndicesHomogeneousWAndInlineComments) {
  const MeshLoadResult r = load_mesh(data("cube_relative.obj"));
  expect_unit_cube(r, "cube_relative");
  // same triangles as the absolute-index file
  const MeshLoadResult ref = load_mesh(data("cube.obj"));
  EXPECT_EQ(r.mesh.triangles, ref.mesh.triangles);
}

TEST(MeshIo, ObjWithWindowsLineEndings) {
  const MeshLoadResult r = load_mesh(data("cube_crlf.obj"));
  expect_unit_cube(r, "cube_crlf");
  EXPECT_EQ(r.mesh.vertices[7], Eigen::Vector3d(0, 1, 1));
}

TEST(MeshIo, OffWithCommentsQuadsAndFaceColour) {
  const MeshLoadResult r = load_mesh(data("cube.off"));
  expect_unit_cube(r, "cube");
  const MeshLoadResult ref = load_mesh(data("cube.obj"));
  EXPECT_EQ(r.mesh.triangles, ref.mesh.triangles);
}

TEST(MeshIo, OffWithCountsOnTheHeaderLine) {
  expect_unit_cube(load_mesh(data("cube_counts_on_header.off")), "cube_counts_on_header");
}

TEST(MeshIo, AsciiStlMergesExactlyEqualVertices) {
  const MeshLoadResult r = load_mesh(data("cube_ascii.stl"));
  expect_unit_cube(r, "cube_ascii");
}

TEST(MeshIo, BinaryStlThatStartsWithSolid) {
  const fs::path path = out_dir() / "binary_solid.stl";
  write_binary_stl(path, "solid cube written as binary STL by the test", cube_triangles());
  expect_unit_cube(load_mesh(path.string()), "binary_solid");
}

TEST(MeshIo, BinaryStlWithoutSolidAndUpperCaseExtension) {
  const fs::path path = out_dir() / "binary_plain.STL";
  write_binary_stl(path, "exported by hand", cube_triangles());
  expect_unit_cube(load_mesh(path.string()), "binary_plain");
}

TEST(MeshIo, BinaryStlWithTrailingBytesWarns) {
  const fs::path path = out_dir() / "binary_trailing.stl";
  write_binary_stl(path, "solid cube with padding", cube_triangles());
  std::ofstream(path, std::ios::binary | std::ios::app).write("\0\0\0\0\0\0", 6);
  const MeshLoadResult r = load_mesh(path.string());
  EXPECT_EQ(r.mesh.triangles.size(), 12u);
  ASSERT_EQ(r.warnings.size(), 1u) << all_warnings(r);
  EXPECT_THAT(r.warnings[0], HasSubstr("ignored 6 bytes after the last of 12 triangles"));
}

TEST(MeshIo, ExtensionIsCaseInsensitive) {
  const fs::path path = out_dir() / "Cube.OBJ";
  fs::copy_file(data("cube.obj"), path, fs::copy_options::overwrite_existing);
  expect_unit_cube(load_mesh(path.string()), "Cube");
}

// ------------------------------------------------------------------ scale option

TEST(MeshIo, ScaleMultipliesCoordinates) {
  MeshLoadOptions options;
  options.scale = 0.05;
  const MeshLoadResult r = load_mesh(data("cube.obj"), options);
  EXPECT_TRUE(r.warnings.empty()) << all_warnings(r);
  EXPECT_TRUE(r.mesh.vertices[6].isApprox(Eigen::Vector3d(0.05, 0.05, 0.05)));
  const MeshProperties p = mesh_properties(r.mesh);
  EXPECT_NEAR(p.signed_volume, 0.05 * 0.05 * 0.05, 1e-18);
  EXPECT_NEAR(p.max_extent, 0.05, 1e-15);
}

TEST(MeshIo, ScaleRemovesTheSizeWarning) {
  const MeshLoadResult raw = load_mesh(shared("bullet_teddy.obj"));
  EXPECT_TRUE(has_warning(raw, "use scale")) << all_warnings(raw);
  MeshLoadOptions options;
  options.scale = 0.0025;  // the README's "scale to ~hand size"
  const MeshLoadResult scaled = load_mesh(shared("bullet_teddy.obj"), options);
  EXPECT_TRUE(scaled.warnings.empty()) << all_warnings(scaled);
  EXPECT_NEAR(mesh_properties(scaled.mesh).max_extent, 41.787 * 0.0025, 1e-3);
}

TEST(MeshIo, RejectsBadScale) {
  for (double s : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN(),
                   std::numeric_limits<double>::infinity()}) {
    MeshLoadOptions options;
    options.scale = s;
    const std::string msg = load_error(data("cube.obj"), options);
    EXPECT_THAT(
        msg, AllOf(HasSubstr("cube.obj"), HasSubstr("scale"), HasSubstr("must be finite and > 0")))
        << "scale " << s;
  }
  MeshLoadOptions zero;
  zero.scale = 0.0;
  EXPECT_THAT(load_error(data("cube.obj"), zero), HasSubstr("'0'"));
}

TEST(MeshIo, ScaleThatOverflowsIsAnError) {
  const fs::path path = out_dir() / "large_coordinates.obj";
  std::ofstream(path) << "v 0 0 0\nv 10 0 0\nv 0 10 0\nv 0 0 10\nf 1 3 2\nf 1 2 4\nf 1 4 3\n"
                         "f 2 3 4\n";
  MeshLoadOptions options;
  options.scale = 1e308;
  EXPECT_THAT(load_error(path.string(), options),
              AllOf(HasSubstr("large_coordinates.obj' line 2"),
                    HasSubstr("vertex 2 coordinate '10' is not finite after scale 1e+308")));
}

// ------------------------------------------------------------------ warnings

TEST(MeshIo, OpenMeshWarnsWithBoundaryEdgeCount) {
  const MeshLoadResult r = load_mesh(data("open_box.obj"));
  EXPECT_EQ(r.mesh.triangles.size(), 10u);
  ASSERT_EQ(r.warnings.size(), 1u) << all_warnings(r);
  EXPECT_THAT(r.warnings[0], AllOf(HasSubstr("open_box.obj"), HasSubstr("open mesh"),
                                   HasSubstr("4 boundary edges")));
}

TEST(MeshIo, DegenerateFacesAreDroppedWithACount) {
  const MeshLoadResult r = load_mesh(data("cube_degenerate.obj"));
  EXPECT_EQ(r.mesh.triangles.size(), 12u);
  EXPECT_TRUE(has_warning(r, "dropped 2 of 14 faces as degenerate")) << all_warnings(r);
  EXPECT_TRUE(has_warning(r, "1 with a repeated vertex index")) << all_warnings(r);
  EXPECT_TRUE(has_warning(r, "1 with zero area")) << all_warnings(r);
  // the midpoint vertex is kept (no renumbering) but reported
  EXPECT_EQ(r.mesh.vertices.size(), 9u);
  EXPECT_TRUE(has_warning(r, "1 vertices are not used")) << all_warnings(r);
  const MeshProperties p = mesh_properties(r.mesh);
  EXPECT_TRUE(p.closed);
  EXPECT_NEAR(p.signed_volume, 1.0, 1e-12);
}

TEST(MeshIo, FaceWithOverflowingAreaIsDropped) {
  // a tetrahedron with 1e153 legs is fine; the extra face's cross product overflows to inf
  const fs::path path = out_dir() / "overflow_area.obj";
  std::ofstream(path) << "v 0 0 0\nv 1e153 0 0\nv 0 1e153 0\nv 0 0 1e153\n"
                         "v 2e154 0 0\nv 0 2e154 0\n"
                         "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\nf 1 5 6\n";
  const MeshLoadResult r = load_mesh(path.string());
  EXPECT_EQ(r.mesh.triangles.size(), 4u);
  EXPECT_TRUE(has_warning(r, "dropped 1 of 5 faces as degenerate (1 with non-finite area)"))
      << all_warnings(r);
  EXPECT_TRUE(has_warning(r, "extent 2e+154 (file units)")) << all_warnings(r);
}

TEST(MeshIo, InwardWoundClosedMeshIsFlipped) {
  const MeshLoadResult r = load_mesh(data("cube_inward.obj"));
  EXPECT_TRUE(has_warning(r, "flipped all faces")) << all_warnings(r);
  EXPECT_NEAR(mesh_properties(r.mesh).signed_volume, 1.0, 1e-12);
}

TEST(MeshIo, TinyObjectWarnsAboutSize) {
  const MeshLoadResult r = load_mesh(data("tiny_tetra.obj"));
  ASSERT_EQ(r.warnings.size(), 1u) << all_warnings(r);
  EXPECT_THAT(r.warnings[0], AllOf(HasSubstr("extent 0.001 (file units)"), HasSubstr("below 5 mm"),
                                   HasSubstr("use scale")));
  MeshLoadOptions options;
  options.scale = 100.0;
  EXPECT_TRUE(load_mesh(data("tiny_tetra.obj"), options).warnings.empty());
}

TEST(MeshIo, LargeObjectWarningNamesTheExtentAndScale) {
  MeshLoadOptions options;
  options.scale = 4.0;
  const MeshLoadResult r = load_mesh(data("cube.obj"), options);
  ASSERT_EQ(r.warnings.size(), 1u) << all_warnings(r);
  EXPECT_THAT(r.warnings[0], AllOf(HasSubstr("cube.obj"), HasSubstr("extent 4.0 (m after scale 4)"),
                                   HasSubstr("looks like millimetres or centimetres: use scale")));
}

TEST(MeshIo, UnknownObjStatementsAreIgnoredWithAWarning) {
  const fs::path path = out_dir() / "curves.obj";
  std::ofstream(path) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\ncstype bspline\ncurv 0 1 1 2\n"
                         "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
  const MeshLoadResult r = load_mesh(path.string());
  EXPECT_EQ(r.mesh.triangles.size(), 4u);
  EXPECT_TRUE(has_warning(r,
                          "ignored 2 line(s) with unsupported statements, the first "
                          "'cstype' at line 5"))
      << all_warnings(r);
}

TEST(MeshIo, ObjPolygonIsFanTriangulated) {
  const fs::path path = out_dir() / "hexagon_prism.obj";
  std::ofstream f(path);
  for (int ring = 0; ring < 2; ++ring) {
    for (int i = 0; i < 6; ++i) {
      const double a = 2.0 * 3.14159265358979323846 * i / 6;
      f << "v " << std::cos(a) << " " << std::sin(a) << " " << ring << "\n";
    }
  }
  f << "f 6 5 4 3 2 1\nf 7 8 9 10 11 12\n";
  for (int i = 0; i < 6; ++i) {
    const int j = (i + 1) % 6;
    f << "f " << i + 1 << " " << j + 1 << " " << j + 7 << " " << i + 7 << "\n";
  }
  f.close();
  const MeshLoadResult r = load_mesh(path.string());
  EXPECT_EQ(r.mesh.triangles.size(), 2u * 4u + 6u * 2u);
  const MeshProperties p = mesh_properties(r.mesh);
  EXPECT_TRUE(p.closed);
  // regular hexagon of circumradius 1: area 3 sqrt(3) / 2, height 1
  EXPECT_NEAR(p.signed_volume, 1.5 * std::sqrt(3.0), 1e-5);
}

// ------------------------------------------------------------------ bad files

TEST(MeshIoErrors, MissingFile) {
  const std::string path = data("no_such_mesh.obj");
  EXPECT_THAT(load_error(path), AllOf(HasSubstr("'" + path + "'"), HasSubstr("file not found")));
  EXPECT_THAT(load_error(data("no_such_mesh.ply")), HasSubstr("file not found"));
}

TEST(MeshIoErrors, DirectoryIsUnreadable) {
  const fs::path dir = out_dir() / "a_directory.obj";
  fs::create_directories(dir);
  EXPECT_THAT(load_error(dir.string()),
              AllOf(HasSubstr(dir.string()), HasSubstr("cannot read: it is a directory")));
}

TEST(MeshIoErrors, FileWithoutReadPermission) {
  const fs::path path = out_dir() / "no_permission.obj";
  fs::copy_file(data("cube.obj"), path, fs::copy_options::overwrite_existing);
  fs::permissions(path, fs::perms::none);
  if (std::ifstream(path).good()) {
    fs::permissions(path, fs::perms::owner_all);
    GTEST_SKIP() << "running with privileges that ignore file permissions";
  }
  const std::string msg = load_error(path.string());
  fs::permissions(path, fs::perms::owner_all);
  EXPECT_THAT(msg, AllOf(HasSubstr("no_permission.obj"), HasSubstr("cannot open the file")));
}

TEST(MeshIoErrors, UnknownExtension) {
  EXPECT_THAT(load_error(data("bad_format.ply")),
              AllOf(HasSubstr("bad_format.ply"), HasSubstr("unknown mesh format '.ply'"),
                    HasSubstr(".obj, .stl, .off")));
}

TEST(MeshIoErrors, ObjParseErrorQuotesLineAndText) {
  EXPECT_THAT(
      load_error(data("bad_parse.obj")),
      AllOf(HasSubstr("bad_parse.obj' line 5"), HasSubstr("'abc'"), HasSubstr("'v 1.0 abc 3.0'")));
}

TEST(MeshIoErrors, ObjNanCoordinateNamesVertexAndLine) {
  EXPECT_THAT(load_error(data("bad_nan.obj")),
              HasSubstr("bad_nan.obj' line 4: vertex 3 has non-finite coordinate 'nan'"));
}

TEST(MeshIoErrors, ObjOverflowingCoordinateIsNonFinite) {
  EXPECT_THAT(load_error(data("bad_inf.obj")),
              HasSubstr("bad_inf.obj' line 3: vertex 2 has non-finite coordinate '1e999'"));
}

TEST(MeshIoErrors, ObjIndexOutOfRange) {
  EXPECT_THAT(load_error(data("bad_index.obj")),
              AllOf(HasSubstr("bad_index.obj' line 7"), HasSubstr("face index '9' out of range"),
                    HasSubstr("4 vertices")));
  EXPECT_THAT(load_error(data("bad_negative_index.obj")),
              AllOf(HasSubstr("bad_negative_index.obj' line 5"),
                    HasSubstr("face index '-4' out of range"), HasSubstr("only 3 vertices")));
  EXPECT_THAT(load_error(data("bad_zero_index.obj")),
              AllOf(HasSubstr("bad_zero_index.obj' line 4"), HasSubstr("'0' is invalid")));
}

TEST(MeshIoErrors, ObjMalformedFaces) {
  EXPECT_THAT(load_error(data("bad_short_face.obj")),
              AllOf(HasSubstr("bad_short_face.obj' line 4"),
                    HasSubstr("face needs at least 3 vertices, got 2")));
  EXPECT_THAT(
      load_error(data("bad_face_token.obj")),
      AllOf(HasSubstr("bad_face_token.obj' line 4"), HasSubstr("cannot parse face index '3x'")));
}

TEST(MeshIoErrors, EmptyMeshes) {
  EXPECT_THAT(load_error(data("bad_empty.obj")),
              AllOf(HasSubstr("bad_empty.obj"), HasSubstr("empty mesh: no vertices")));
  EXPECT_THAT(load_error(data("bad_no_faces.obj")),
              AllOf(HasSubstr("bad_no_faces.obj"), HasSubstr("empty mesh: no faces (3 vertices)")));
  EXPECT_THAT(load_error(data("bad_zero_bytes.stl")),
              AllOf(HasSubstr("bad_zero_bytes.stl"), HasSubstr("the file is empty (0 bytes)")));
}

TEST(MeshIoErrors, AllFacesDegenerate) {
  EXPECT_THAT(load_error(data("bad_all_degenerate.obj")),
              AllOf(HasSubstr("bad_all_degenerate.obj"),
                    HasSubstr("all 2 faces are degenerate (2 with a repeated vertex index)"),
                    HasSubstr("line 5")));
  // collinear faces only: nothing survives either
  const fs::path path = out_dir() / "collinear.obj";
  std::ofstream(path) << "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n";
  EXPECT_THAT(load_error(path.string()),
              HasSubstr("all 1 faces are degenerate (1 with zero area)"));
}

TEST(MeshIoErrors, OffTruncatedHeaderAndIndex) {
  EXPECT_THAT(load_error(data("bad_truncated.off")),
              AllOf(HasSubstr("bad_truncated.off"), HasSubstr("ends after 3 of 4 vertices")));
  EXPECT_THAT(load_error(data("bad_header.off")),
              AllOf(HasSubstr("bad_header.off' line 2"), HasSubstr("missing 'OFF' header"),
                    HasSubstr("'PLY'")));
  EXPECT_THAT(load_error(data("bad_index.off")),
              AllOf(HasSubstr("bad_index.off' line 9"), HasSubstr("face index '4' out of range")));
  EXPECT_THAT(load_error(data("bad_nan.off")),
              HasSubstr("bad_nan.off' line 5: vertex 2 (0-based) has non-finite coordinate 'inf'"));
}

TEST(MeshIoErrors, AsciiStlErrors) {
  EXPECT_THAT(load_error(data("bad_keyword.stl")),
              AllOf(HasSubstr("bad_keyword.stl' line 6"), HasSubstr("unexpected 'vertx'")));
  EXPECT_THAT(load_error(data("bad_nan.stl")),
              HasSubstr("bad_nan.stl' line 6: facet 1 vertex 3 has non-finite coordinate 'NaN'"));
}

TEST(MeshIoErrors, BinaryStlTruncated) {
  const fs::path path = out_dir() / "truncated.stl";
  write_binary_stl(path, "cube", cube_triangles(), -1, 20);
  EXPECT_THAT(load_error(path.string()),
              AllOf(HasSubstr("truncated.stl"), HasSubstr("truncated"),
                    HasSubstr("84 + 50 * 12 = 684 bytes, the file has 664")));
  // a binary file whose header starts with "solid" and whose size is off is not taken for
  // ascii STL: the message explains the binary size
  const fs::path solid = out_dir() / "truncated_solid.stl";
  write_binary_stl(solid, "solid cube", cube_triangles(), -1, 20);
  EXPECT_THAT(load_error(solid.string()),
              AllOf(HasSubstr("truncated_solid.stl"), HasSubstr("holds binary data"),
                    HasSubstr("truncated"), HasSubstr("84 + 50 * 12 = 684 bytes")));
  // an ascii file of another program that starts with "solid" but has no facets
  const fs::path word = out_dir() / "solid_word.stl";
  std::ofstream(word) << "solid geometry notes\nnothing here\n";
  EXPECT_THAT(load_error(word.string()),
              AllOf(HasSubstr("solid_word.stl' line 2"), HasSubstr("unexpected 'nothing'")));
}

TEST(MeshIoErrors, BinaryStlNanNamesTriangleAndVertex) {
  std::vector<StlTriangle> tris = cube_triangles();
  tris[4].v[1][2] = std::numeric_limits<float>::quiet_NaN();
  const fs::path path = out_dir() / "nan_binary.stl";
  write_binary_stl(path, "solid nan", tris);
  EXPECT_THAT(load_error(path.string()),
              AllOf(HasSubstr("nan_binary.stl"),
                    HasSubstr("triangle 5 vertex 2 (byte offset 308) has non-finite coordinate")));
}

TEST(MeshIoErrors, BinaryStlWithZeroTriangles) {
  const fs::path path = out_dir() / "zero_triangles.stl";
  write_binary_stl(path, "solid nothing", {});
  EXPECT_THAT(load_error(path.string()),
              AllOf(HasSubstr("zero_triangles.stl"), HasSubstr("empty mesh")));
}

// ------------------------------------------------------------------ the shared real meshes

struct SharedMesh {
  const char* file;
  int vertices, faces;
  double max_extent;    // README table, file units
  const char* warning;  // expected single warning (substring), or nullptr for none
};

// README.md of /work/shared/meshes; the five scans with pinch pairs carry zero-area faces along
// those seams: the loader keeps them (dropping them would open the mesh) and says so
const SharedMesh kShared[] = {
    {"bullet_mug.obj", 446, 864, 0.122, "open mesh: 24 boundary edges"},
    {"bullet_cup.obj", 4094, 8192, 0.138, "kept 2 zero-area face(s)"},
    {"bullet_teddy.obj", 1598, 3192, 41.787,
     "extent 41.8 (file units) looks like millimetres or centimetres: use scale"},
    {"bullet_banana.obj", 552, 1100, 0.228, nullptr},
    {"bullet_soccerball.obj", 4526, 9048, 1.007, nullptr},
    {"bullet_bunny_lowres.obj", 453, 902, 1.975, nullptr},
    {"bullet_torus.obj", 576, 1152, 2.5, nullptr},
    {"bullet_bread.obj", 346, 688, 2.404, nullptr},
    {"bullet_paper_roll.obj", 427, 854, 1.667, nullptr},
    {"bullet_boot.obj", 361, 718, 1.726, nullptr},
    {"bullet_toy_cylinder.obj", 64, 124, 0.116, nullptr},
    {"bullet_random_obj_000.obj", 247, 474, 8.016, "extent 8.0 (file units)"},
    {"ycb_025_mug.obj", 8188, 16384, 0.117, "kept 6 zero-area face(s)"},
    {"ycb_006_mustard_bottle.obj", 8194, 16384, 0.191, "kept 2 zero-area face(s)"},
    {"ycb_021_bleach_cleanser.obj", 8194, 16384, 0.251, nullptr},
    {"ycb_005_tomato_soup_can.obj", 8178, 16384, 0.102, "kept 2 zero-area face(s)"},
    {"ycb_003_cracker_box.obj", 8194, 16384, 0.213, nullptr},
    {"ycb_011_banana.obj", 8194, 16384, 0.178, nullptr},
    {"ycb_035_power_drill.obj", 8194, 16384, 0.188, "kept 2 zero-area face(s)"},
    {"ycb_048_hammer.obj", 8194, 16384, 0.333, nullptr},
    {"ycb_044_flat_screwdriver.obj", 8194, 16384, 0.162, nullptr},
    {"ycb_037_scissors.obj", 8188, 16384, 0.202, nullptr},
    {"ycb_056_tennis_ball.obj", 8194, 16384, 0.067, nullptr},
    {"ycb_077_rubiks_cube.obj", 8194, 16384, 0.076, nullptr},
    {"ycb_019_pitcher_base.obj", 8192, 16384, 0.242, nullptr},
    {"ycb_065-a_cups.obj", 8190, 16384, 0.062, nullptr},
    {"ycb_040_large_marker.obj", 8192, 16384, 0.121, nullptr},
};

TEST(MeshIoShared, TableCoversEverySharedMesh) {
  std::set<std::string> on_disk, listed;
  for (const auto& entry : fs::directory_iterator(GRASPSIM_SHARED_MESHES_DIR)) {
    if (entry.path().extension() == ".obj") on_disk.insert(entry.path().filename().string());
  }
  for (const SharedMesh& m : kShared) listed.insert(m.file);
  EXPECT_EQ(on_disk.size(), 27u);
  EXPECT_EQ(on_disk, listed);
}

TEST(MeshIoShared, AllLoadWithTheExpectedWarnings) {
  for (const SharedMesh& m : kShared) {
    SCOPED_TRACE(m.file);
    const MeshLoadResult r = load_mesh(shared(m.file));
    EXPECT_EQ(r.mesh.name, fs::path(m.file).stem().string());
    EXPECT_EQ(static_cast<int>(r.mesh.vertices.size()), m.vertices);
    EXPECT_EQ(static_cast<int>(r.mesh.triangles.size()), m.faces);  // nothing dropped
    if (m.warning) {
      ASSERT_EQ(r.warnings.size(), 1u) << all_warnings(r);
      EXPECT_THAT(r.warnings[0], AllOf(HasSubstr(m.file), HasSubstr(m.warning)));
    } else {
      EXPECT_TRUE(r.warnings.empty()) << all_warnings(r);
    }
    EXPECT_NEAR(mesh_properties(r.mesh).max_extent, m.max_extent, 0.002 * m.max_extent + 1e-3);
  }
}

}  // namespace
}  // namespace gs
