// Random surface samples of a triangle mesh (thesis Ch. 4, "Sampling"; Osada et al. 2002):
// a triangle is chosen with probability proportional to its area, then a point uniformly on
// it, with the triangle's normal. Works on open meshes (the normal follows the winding).
#pragma once

#include <graspsim/planner/mesh.h>

#include <Eigen/Core>

#include <cstdint>
#include <random>
#include <vector>

namespace gs {

// a point on a surface with its unit normal (outward for an outward-wound object mesh; for
// hand samples the normal points into the hand, see hand_model.h)
struct SurfaceSample {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();  // m
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
  int triangle = -1;  // source triangle, -1 when not from a mesh
};

// uniform double in [0, 1) from 53 bits of the generator (the same on every platform, unlike
// std::uniform_real_distribution, whose algorithm is implementation-defined)
double uniform01(std::mt19937_64& rng);

// `count` samples (>= 0). the sequence is fully determined by the state of rng. throws
// InputError for a negative count or a mesh without any triangle of positive area.
std::vector<SurfaceSample> sample_surface(const TriangleMesh& mesh, int count,
                                          std::mt19937_64& rng);

// round(area * per_m2) samples (at least min_count) for a density in samples per square metre.
// the thesis's "samples per unit area" (about 10 in its Fig. 4.9-4.11) is per square unit of
// its scene, whose unit is not stated; with centimetres that is 1e5 per m^2. throws InputError
// for a density that is not finite > 0 or a count above max_count (a typo guard).
std::vector<SurfaceSample> sample_surface_density(const TriangleMesh& mesh, double per_m2,
                                                  std::mt19937_64& rng, int min_count = 3,
                                                  int max_count = 1000000);

}  // namespace gs
