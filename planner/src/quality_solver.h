// Internal: the exact hull-depth solver behind grasp_quality (not a public header).
#pragma once

#include <graspsim/planner/quality.h>

#include <Eigen/Core>

#include <functional>
#include <string>
#include <vector>

namespace gs::quality_internal {

// tolerances, relative to the scale s = max_i |w_i| of the wrench set. Shared by the exact
// solver and the qhull reference so that both classify the same inputs the same way.
// a wrench set whose points all lie within kRankTol*s of a (k<dim)-flat is degenerate
inline constexpr double kRankTol = 1e-10;
// |signed distance| <= kZeroTol*s counts as "origin on the boundary": epsilon 0, no closure
inline constexpr double kZeroTol = 1e-12;
// expanding polytope: a point farther than kHullTol*s beyond a facet is outside it
inline constexpr double kHullTol = 1e-13;

enum class DepthKind {
  kInside,    // origin strictly inside a full-dimensional hull: signed_distance = epsilon > 0
  kBoundary,  // full-dimensional hull, origin on its boundary (within kZeroTol)
  kOutside,   // full-dimensional hull, origin outside
  kFlat,      // the wrench set spans fewer than dim dimensions
  kFailed,    // the computation failed (message says why)
};

struct DepthResult {
  DepthKind kind = DepthKind::kFailed;
  double signed_distance = 0.0;  // min over unit u of max_i u.w_i (snapped to 0 near 0)
  Eigen::VectorXd direction;     // the minimising unit u (empty when failed)
  int rank = 0;                  // affine dimension of the point set
  double scale = 0.0;            // max_i |w_i|
  std::string message;
  int support_queries = 0;
  int facets_created = 0;
};

// Points must all have size 3 or all size 6 and be finite (checked by the caller).
DepthResult hull_depth(const std::vector<Eigen::VectorXd>& points);

// the wrenches of a grasp (grasp_wrenches) handed to a hull evaluator (ours or qhull's), with
// the grasp's com, torque scale and warnings added to the result and the total time measured
using HullQuality = std::function<QualityResult(const std::vector<Eigen::VectorXd>&, bool)>;
QualityResult grasp_quality_with(const std::vector<Contact>& contacts, const QualityOptions& options,
                                 const HullQuality& hull);

}  // namespace gs::quality_internal
