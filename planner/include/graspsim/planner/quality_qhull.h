// Reference implementation of the grasp quality measures on a full convex hull built with
// libqhull_r (reentrant, no global state). Slow (the whole hull is built); used to
// cross-check the exact solver of quality.h and to compute the hull volume.
#pragma once

#include <graspsim/planner/quality.h>

#include <Eigen/Core>

#include <string>
#include <vector>

namespace gs {

// Same contract and result fields as wrench_hull_quality. Method: a rank check (SVD) first;
// a flat set (rank < dim) is projected onto its affine span and hulled there (or handled in
// closed form for rank <= 1). Full-dimensional sets are hulled with qhull options "Qt"
// (triangulated, no joggle; qhull's default precise merging). Epsilon = min over facets of
// -offset when every facet has the origin inside; otherwise the signed distance is minus
// the distance from the origin to the nearest visible (triangulated) facet simplex, found by
// enumerating the simplex's faces. A qhull error gives status kFailed with qhull's message.
// compute_volume: qhull's total volume (0 for a flat set).
QualityResult wrench_hull_quality_qhull(const std::vector<Eigen::VectorXd>& wrenches,
                                        bool compute_volume = true);

// grasp_wrenches(contacts, options) then wrench_hull_quality_qhull (volume only when
// options.compute_volume). Throws InputError as grasp_wrenches does.
QualityResult grasp_quality_qhull(const std::vector<Contact>& contacts,
                                  const QualityOptions& options = {});

// Volume of the convex hull of the points (any common size 2..8; 0 for a flat set).
// Returns false and sets *message when qhull fails.
bool wrench_hull_volume_qhull(const std::vector<Eigen::VectorXd>& wrenches, double* volume,
                              std::string* message);

}  // namespace gs
