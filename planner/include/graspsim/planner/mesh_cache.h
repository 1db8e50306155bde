// A process-wide cache of structures built from a mesh (a distance tree, a collision shape),
// keyed by the mesh's content: the same vertices and triangles give the same structure,
// whatever the mesh's name or which copy of it is asked about. The stages of a plan each need
// the object's, and so do the copies of the mesh that worlds keep.
#pragma once

#include <graspsim/planner/mesh.h>

#include <algorithm>
#include <cstddef>
#include <functional>
#include <memory>
#include <mutex>
#include <string_view>
#include <vector>

namespace gs {

// a hash of the vertices' and triangles' bytes (the name does not count)
inline std::size_t mesh_content_hash(const TriangleMesh& mesh) {
  const std::string_view v(reinterpret_cast<const char*>(mesh.vertices.data()),
                           mesh.vertices.size() * sizeof(Eigen::Vector3d));
  const std::string_view t(reinterpret_cast<const char*>(mesh.triangles.data()),
                           mesh.triangles.size() * sizeof(Eigen::Vector3i));
  const std::size_t hv = std::hash<std::string_view>{}(v), ht = std::hash<std::string_view>{}(t);
  return hv ^ (ht + 0x9e3779b97f4a7c15ull + (hv << 6) + (hv >> 2));
}

inline bool mesh_same_content(const TriangleMesh& a, const TriangleMesh& b) {
  return a.vertices.size() == b.vertices.size() && a.triangles.size() == b.triangles.size() &&
         std::equal(a.vertices.begin(), a.vertices.end(), b.vertices.begin()) &&
         std::equal(a.triangles.begin(), a.triangles.end(), b.triangles.begin());
}

// the structure of type T for mesh from the cache of the last `Capacity` meshes asked for (one
// cache per T), made by build(mesh) on a miss (outside the lock: two threads may both build
// one, the second is dropped). Thread-safe; build's exceptions pass through.
template <class T, std::size_t Capacity = 4>
std::shared_ptr<T> mesh_cached(const TriangleMesh& mesh, const std::function<std::shared_ptr<T>(const TriangleMesh&)>& build) {
  struct Entry {
    std::size_t hash;
    std::shared_ptr<const TriangleMesh> mesh;
    std::shared_ptr<T> value;
  };
  static std::mutex mutex;
  static std::vector<Entry> entries;
  const std::size_t hash = mesh_content_hash(mesh);
  auto find = [&]() -> std::shared_ptr<T> {
    for (std::size_t i = 0; i < entries.size(); ++i) {
      if (entries[i].hash == hash && mesh_same_content(*entries[i].mesh, mesh)) {
        std::rotate(entries.begin(), entries.begin() + static_cast<std::ptrdiff_t>(i),
                    entries.begin() + static_cast<std::ptrdiff_t>(i) + 1);
        return entries.front().value;
      }
    }
    return nullptr;
  };
  {
    std::lock_guard<std::mutex> lock(mutex);
    if (auto hit = find()) return hit;
  }
  std::shared_ptr<T> built = build(mesh);
  auto copy = std::make_shared<const TriangleMesh>(mesh);
  std::lock_guard<std::mutex> lock(mutex);
  if (auto hit = find()) return hit;
  entries.insert(entries.begin(), Entry{hash, std::move(copy), built});
  if (entries.size() > Capacity) entries.resize(Capacity);
  return built;
}

}  // namespace gs
