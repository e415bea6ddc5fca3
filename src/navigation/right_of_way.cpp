#include "vipro/navigation/right_of_way.hpp"

#include <cmath>

namespace vipro::navigation {

bool gives_way(physics::Vec2 mine, physics::Vec2 theirs) {
  const double lm = std::hypot(mine.x, mine.y), lt = std::hypot(theirs.x, theirs.y);
  if (lm <= 1e-12 || lt <= 1e-12 || dot(mine, theirs) >= 0.0) return false;
  const double east = theirs.x / lt - mine.x / lm, north = theirs.y / lt - mine.y / lm;
  constexpr double tie = 1e-9;  // unit components that differ less than this are the same
  if (std::fabs(east) > tie) return east > 0.0;
  return north > tie;
}

}  // namespace vipro::navigation
