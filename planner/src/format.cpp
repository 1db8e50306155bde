// Shortest round-trip formatting of doubles; see format.h.
#include <graspsim/planner/format.h>

#include <charconv>
#include <cmath>

namespace gs {

std::string format_number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace gs
