// The wrist moved along the palm normal until the palm just touches; see palm_seating.h.
#include <graspsim/planner/palm_seating.h>

#include <graspsim/planner/error.h>
#include <graspsim/planner/format.h>
#include <graspsim/planner/hand_clearance.h>

#include <cmath>
#include <limits>

namespace gs {

const char* palm_seat_status_name(PalmSeatStatus s) {
  switch (s) {
    case PalmSeatStatus::kUnchanged: return "unchanged";
    case PalmSeatStatus::kBackedOff: return "backed_off";
    case PalmSeatStatus::kApproached: return "approached";
    case PalmSeatStatus::kCannotClear: return "cannot_clear";
    case PalmSeatStatus::kCannotReach: return "cannot_reach";
  }
  return "?";
}

PalmSeatResult seat_palm(const HandModel& hand, const KinematicState& state, const MeshDistance& object,
                         const Eigen::Isometry3d& X_OH, bool palm_needed, const PalmSeatOptions& o) {
  auto check = [](double v, bool strict, const char* name) {
    if (!std::isfinite(v) || (strict ? !(v > 0.0) : !(v >= 0.0)))
      throw InputError(std::string("palm seating option ") + name + (strict ? " must be > 0" : " must be >= 0") +
                       ", got " + format_number(v));
  };
  check(o.touch_tolerance, true, "touch_tolerance");
  check(o.max_backoff, false, "max_backoff");
  check(o.max_approach, false, "max_approach");
  check(o.resolution, true, "resolution");
  HandClearanceOptions co;
  co.capsules = false;
  // a coarser surface grid than the validity's: on a convex surface of radius >= 30 mm its
  // points miss the smallest gap by at most (3 mm / 2)^2 / 60 mm = 0.04 mm
  co.convex_step = 0.003;
  co.max_gap = std::max(0.01, o.max_approach + o.touch_tolerance);
  PalmSeatResult r;
  r.X_OH = X_OH;
  auto pose = [&](double s) -> Eigen::Isometry3d { return X_OH * Eigen::Translation3d(0.0, 0.0, s); };
  auto gap = [&](double s) {
    ++r.evaluations;
    double g = std::numeric_limits<double>::infinity();
    for (const ColliderClearance& c : hand_clearances(hand, state, object, pose(s), co)) g = std::min(g, c.gap);
    return g;
  };
  const double target = 0.5 * o.touch_tolerance;
  r.gap_before = gap(0.0);
  r.gap = r.gap_before;
  const bool overlaps = r.gap_before < 0.0;
  const bool hovers = palm_needed && r.gap_before > o.touch_tolerance;
  if (!overlaps && !hovers) return r;
  // a bracket [lo, hi] of offsets with gap(lo) < target <= gap(hi): outwards for an overlap,
  // inwards for a palm that must come down
  double lo, hi, g_lo, g_hi;
  if (overlaps) {
    lo = 0.0;
    g_lo = r.gap_before;
    hi = std::min(o.max_backoff, std::max(o.resolution, target - g_lo));
    g_hi = gap(hi);
    while (g_hi < target && hi < o.max_backoff) {
      lo = hi;
      g_lo = g_hi;
      hi = std::min(o.max_backoff, hi + std::max(target - g_hi, o.resolution));
      g_hi = gap(hi);
    }
    if (g_hi < target) {
      r.status = PalmSeatStatus::kCannotClear;
      return r;
    }
  } else {
    hi = 0.0;
    g_hi = r.gap_before;
    // the gap shrinks by at most |ds|: step by the gap left
    lo = hi;
    g_lo = g_hi;
    while (g_lo >= target && -lo < o.max_approach) {
      hi = lo;
      g_hi = g_lo;
      const double step = std::isfinite(g_lo) ? std::max(g_lo - target, o.resolution) : co.max_gap;
      lo = std::max(-o.max_approach, lo - step);
      g_lo = gap(lo);
    }
    if (g_lo >= target) {
      r.status = PalmSeatStatus::kCannotReach;
      return r;
    }
  }
  while (hi - lo > o.resolution) {
    const double mid = 0.5 * (lo + hi);
    const double g = gap(mid);
    if (g < target) {
      lo = mid;
      g_lo = g;
    } else {
      hi = mid;
      g_hi = g;
    }
  }
  r.offset = hi;
  r.X_OH = pose(hi);
  r.gap = g_hi;
  r.status = overlaps ? PalmSeatStatus::kBackedOff : PalmSeatStatus::kApproached;
  return r;
}

}  // namespace gs
