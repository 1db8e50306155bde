// Units at the edges: angles are radians inside and degrees in files, options named *_deg and
// messages; kDeg converts (x_deg * kDeg is in radians, x_rad / kDeg in degrees).
#pragma once

#include <numbers>

namespace gs {

inline constexpr double kDeg = std::numbers::pi / 180.0;  // radians per degree

}  // namespace gs
