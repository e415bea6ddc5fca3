#include "vipro/navigation/turn_guard.hpp"

#include <algorithm>
#include <cmath>

namespace vipro::navigation {

namespace {

using physics::Vec2;

// the half-width of box b's projection on the unit `axis`
double extent(double c, double s, Vec2 axis, BoxShape shape) {
  return shape.half_length * std::fabs(c * axis.x + s * axis.y) + shape.half_width * std::fabs(-s * axis.x + c * axis.y);
}

}  // namespace

double box_gap(const physics::Pose& a, const physics::Pose& b, BoxShape shape) {
  const double ca = std::cos(a.theta), sa = std::sin(a.theta), cb = std::cos(b.theta), sb = std::sin(b.theta);
  const Vec2 axes[4] = {{ca, sa}, {-sa, ca}, {cb, sb}, {-sb, cb}};
  const Vec2 d{b.x - a.x, b.y - a.y};
  double gap = -1e300;
  for (const Vec2& n : axes) {
    const double apart = std::fabs(d.x * n.x + d.y * n.y);
    gap = std::max(gap, apart - extent(ca, sa, n, shape) - extent(cb, sb, n, shape));
  }
  return gap;
}

TurnVerdict judge_turn(const physics::Pose& pose, double turn, std::span<const physics::Pose> others, BoxShape shape,
                       double needed) {
  const physics::Pose turned{pose.x, pose.y, pose.theta + turn};
  for (const physics::Pose& o : others) {
    const double after = box_gap(turned, o, shape);
    if (after >= needed || after >= box_gap(pose, o, shape)) continue;
    const double ahead = std::cos(pose.theta) * (pose.x - o.x) + std::sin(pose.theta) * (pose.y - o.y);
    return {true, ahead >= 0.0 ? 1.0 : -1.0};
  }
  return {};
}

}  // namespace vipro::navigation
