// Simplifying a fine mesh for planning: a 2-million-triangle scan carries no more of the
// object's shape at the hand's scale (finger pads ~8 mm, the 1 mm penetration tolerance) than a
// mesh of fifty thousand triangles, but costs every stage (distance grid, collision tree,
// rendering) in proportion. simplify_mesh collapses edges (meshoptimizer's quadric
// simplifier, Debian libmeshoptimizer-dev) until the triangle budget is met or the next
// collapse would move the surface more than the error bound; the kept vertices are vertices of
// the input (none move), the winding is kept.
#pragma once

#include <graspsim/planner/mesh.h>

namespace gs {

struct SimplifyOptions {
  int max_triangles = 50000;   // budget (> 3); a mesh within it is returned unchanged
  double max_error = 5e-5;     // m (> 0): meshoptimizer's bound on the surface deviation
};

struct SimplifyResult {
  TriangleMesh mesh;
  bool simplified = false;    // false: the input was within the budget (mesh is a copy)
  int triangles_before = 0;
  double error = 0.0;         // m: meshoptimizer's estimate of the deviation (0 unchanged)
};

// throws InputError for options out of range (quoting the value)
SimplifyResult simplify_mesh(const TriangleMesh& mesh, const SimplifyOptions& options = {});

}  // namespace gs
