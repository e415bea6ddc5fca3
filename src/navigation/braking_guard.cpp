#include "vipro/navigation/braking_guard.hpp"

#include <algorithm>
#include <cmath>

namespace vipro::navigation {

double approach_limit(double distance, double keep, double decel, double lag) {
  const double gap = distance - keep;
  if (gap <= 0.0) return 0.0;  // already too close: only away
  const double a = decel * lag;
  return -a + std::sqrt(a * a + decel * gap);
}

double guarded_speed(double speed, physics::Vec2 heading, std::span<const Approach> bounds) {
  double lo = speed < 0.0 ? speed : 0.0, hi = speed > 0.0 ? speed : 0.0;
  for (const Approach& b : bounds) {
    const double rate = heading.x * b.towards.x + heading.y * b.towards.y;  // closing per unit s
    if (rate > 1e-12)
      hi = std::min(hi, b.limit / rate);
    else if (rate < -1e-12)
      lo = std::max(lo, b.limit / rate);
  }
  return std::clamp(speed, lo, hi);
}

}  // namespace vipro::navigation
