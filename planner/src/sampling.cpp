// Osada et al. (2002) area-weighted surface sampling: a cumulative area table searched with
// a binary search, then the point (1 - sqrt(r1)) A + sqrt(r1) (1 - r2) B + sqrt(r1) r2 C,
// which is uniform on the triangle (Osada et al., "Shape distributions", ACM TOG 21(4), s4).
#include <graspsim/planner/sampling.h>

#include <graspsim/planner/error.h>
#include <graspsim/planner/mesh_properties.h>
#include <graspsim/planner/format.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <string>

namespace gs {

double uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0);  // 2^-53
}

std::vector<SurfaceSample> sample_surface(const TriangleMesh& mesh, int count,
                                          std::mt19937_64& rng) {
  if (count < 0) {
    throw InputError("sample count for mesh '" + mesh.name + "' must be >= 0, got " +
                     std::to_string(count));
  }
  const int nv = static_cast<int>(mesh.vertices.size());
  std::vector<double> cumulative;
  cumulative.reserve(mesh.triangles.size());
  double total = 0.0;
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      if (t[k] < 0 || t[k] >= nv) {
        throw InputError("mesh '" + mesh.name + "': vertex index " + std::to_string(t[k]) +
                         " out of range");
      }
    }
    const Eigen::Vector3d& a = mesh.vertices[static_cast<size_t>(t[0])];
    const double area = 0.5 * (mesh.vertices[static_cast<size_t>(t[1])] - a)
                                  .cross(mesh.vertices[static_cast<size_t>(t[2])] - a)
                                  .norm();
    total += std::isfinite(area) ? area : 0.0;
    cumulative.push_back(total);
  }
  if (!(total > 0.0)) {
    throw InputError("mesh '" + mesh.name + "' has no triangle of positive area to sample");
  }
  std::vector<SurfaceSample> out;
  out.reserve(static_cast<size_t>(count));
  for (int i = 0; i < count; ++i) {
    const double u = uniform01(rng) * total;
    size_t ti = static_cast<size_t>(std::upper_bound(cumulative.begin(), cumulative.end(), u) -
                                    cumulative.begin());
    ti = std::min(ti, cumulative.size() - 1);
    // u rounded up to total: step back over trailing zero-area triangles
    while (ti > 0 && cumulative[ti] == cumulative[ti - 1]) --ti;
    const auto& t = mesh.triangles[ti];
    const Eigen::Vector3d& a = mesh.vertices[static_cast<size_t>(t[0])];
    const Eigen::Vector3d& b = mesh.vertices[static_cast<size_t>(t[1])];
    const Eigen::Vector3d& c = mesh.vertices[static_cast<size_t>(t[2])];
    const double s1 = std::sqrt(uniform01(rng));
    const double r2 = uniform01(rng);
    SurfaceSample s;
    s.p = (1.0 - s1) * a + s1 * (1.0 - r2) * b + s1 * r2 * c;
    s.n = (b - a).cross(c - a).normalized();
    s.triangle = static_cast<int>(ti);
    out.push_back(s);
  }
  return out;
}

std::vector<SurfaceSample> sample_surface_density(const TriangleMesh& mesh, double per_m2,
                                                  std::mt19937_64& rng, int min_count,
                                                  int max_count) {
  if (!std::isfinite(per_m2) || per_m2 <= 0.0) {
    throw InputError("samples per square metre for mesh '" + mesh.name +
                     "' must be finite and > 0, got " + format_number(per_m2));
  }
  const double area = mesh_properties(mesh).area;
  const double n = std::max(static_cast<double>(min_count), std::round(area * per_m2));
  if (n > static_cast<double>(max_count)) {
    throw InputError("mesh '" + mesh.name + "': " + format_number(per_m2) + " samples per m^2 on " +
                     format_number(area) + " m^2 gives " + format_number(n) +
                     " samples, more than the limit " + std::to_string(max_count) +
                     " (check the scale of the mesh)");
  }
  return sample_surface(mesh, static_cast<int>(n), rng);
}

}  // namespace gs
