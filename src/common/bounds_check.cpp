#include "swan/common/bounds_check.hpp"

#include <cmath>

namespace swan {

std::string BoundsText(const Bounds& b, std::string_view unit) {
  std::string out;
  const bool has_min = std::isfinite(b.min), has_max = std::isfinite(b.max);
  if (has_min && has_max) {
    out.append("in ").append(b.min_open ? "(" : "[").append(FormatNumber(b.min)).append(", ");
    out.append(FormatNumber(b.max)).append(b.max_open ? ")" : "]");
  } else if (has_min) {
    out.append(b.min_open ? "> " : ">= ").append(FormatNumber(b.min));
  } else if (has_max) {
    out.append(b.max_open ? "< " : "<= ").append(FormatNumber(b.max));
  } else {
    out.append("finite");
  }
  if (!unit.empty()) out.append(" ").append(unit);
  return out;
}

}  // namespace swan
