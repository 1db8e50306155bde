// simplify_mesh: vertex welding and meshoptimizer's edge-collapse simplification
#include <graspsim/planner/error.h>
#include <graspsim/planner/format.h>
#include <graspsim/planner/mesh_simplify.h>

#include <meshoptimizer.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace gs {

SimplifyResult simplify_mesh(const TriangleMesh& mesh, const SimplifyOptions& options) {
  if (options.max_triangles <= 3) {
    throw InputError("simplify: max_triangles must be > 3, got " + std::to_string(options.max_triangles));
  }
  if (!std::isfinite(options.max_error) || options.max_error <= 0.0) {
    throw InputError("simplify: max_error must be finite and > 0 (m), got " + format_number(options.max_error));
  }
  SimplifyResult r;
  r.triangles_before = static_cast<int>(mesh.triangles.size());
  if (r.triangles_before <= options.max_triangles) {
    r.mesh = mesh;
    return r;
  }
  if (mesh.vertices.size() > std::numeric_limits<unsigned int>::max()) {
    throw InputError("simplify: mesh '" + mesh.name + "' has too many vertices");
  }
  // float positions (meshoptimizer's input) and the index buffer
  std::vector<float> p(3 * mesh.vertices.size());
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    for (int k = 0; k < 3; ++k) p[3 * i + static_cast<size_t>(k)] = static_cast<float>(mesh.vertices[i][k]);
  }
  std::vector<unsigned int> idx(3 * mesh.triangles.size());
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) idx[3 * t + static_cast<size_t>(k)] = static_cast<unsigned int>(mesh.triangles[t][k]);
  }
  // weld vertices at the same position (a triangle soup, as STL gives, has no shared edges to
  // collapse)
  std::vector<unsigned int> remap(mesh.vertices.size());
  const size_t unique = meshopt_generateVertexRemap(remap.data(), idx.data(), idx.size(), p.data(),
                                                    mesh.vertices.size(), 3 * sizeof(float));
  std::vector<float> pw(3 * unique);
  meshopt_remapVertexBuffer(pw.data(), p.data(), mesh.vertices.size(), 3 * sizeof(float), remap.data());
  std::vector<unsigned int> iw(idx.size());
  meshopt_remapIndexBuffer(iw.data(), idx.data(), idx.size(), remap.data());
  // the error bound relative to the mesh's extent, meshoptimizer's unit
  const float scale = meshopt_simplifyScale(pw.data(), unique, 3 * sizeof(float));
  const float relative = scale > 0.0f ? static_cast<float>(options.max_error / scale) : 0.0f;
  std::vector<unsigned int> out(iw.size());
  float result_error = 0.0f;
  const size_t n = meshopt_simplify(out.data(), iw.data(), iw.size(), pw.data(), unique, 3 * sizeof(float),
                                    3 * static_cast<size_t>(options.max_triangles), relative, 0, &result_error);
  out.resize(n);
  // the kept vertices, renumbered in their input order; the positions in double from the input
  std::vector<int> welded_to_input(unique, -1);
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    if (welded_to_input[remap[i]] < 0) welded_to_input[remap[i]] = static_cast<int>(i);
  }
  std::vector<int> new_index(unique, -1);
  r.mesh.name = mesh.name;
  for (unsigned int v : out) {
    if (new_index[v] < 0) {
      new_index[v] = static_cast<int>(r.mesh.vertices.size());
      r.mesh.vertices.push_back(mesh.vertices[static_cast<size_t>(welded_to_input[v])]);
    }
  }
  r.mesh.triangles.reserve(n / 3);
  for (size_t t = 0; t + 2 < n; t += 3) {
    r.mesh.triangles.emplace_back(new_index[out[t]], new_index[out[t + 1]], new_index[out[t + 2]]);
  }
  r.simplified = true;
  r.error = static_cast<double>(result_error) * static_cast<double>(scale);
  return r;
}

}  // namespace gs
