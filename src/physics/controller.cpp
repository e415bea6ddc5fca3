#include "vipro/physics/controller.hpp"

#include <algorithm>
#include <cmath>

namespace vipro::physics {

WheelCommand go_to(const Pose& pose, Vec2 target, const RobotsDef& def) {
  const double dx = target.x - pose.x, dy = target.y - pose.y;
  const double rho = std::hypot(dx, dy);
  if (rho == 0.0) return {};
  const double alpha = wrap_angle(std::atan2(dy, dx) - pose.theta);
  const double v = def.k_distance * rho * std::cos(alpha);
  const double beta = fold_bearing(alpha);
  const double omega = def.k_heading * beta * std::min(1.0, rho / def.position_tolerance);
  double left = v - omega * def.wheel_base / 2.0;
  double right = v + omega * def.wheel_base / 2.0;
  const double biggest = std::max(std::fabs(left), std::fabs(right));
  if (biggest > def.max_wheel_speed) {
    const double s = def.max_wheel_speed / biggest;
    left *= s;
    right *= s;
  }
  return {left, right};
}

void DirectController::update(std::span<const RobotSample> robots) {
  targets_.resize(robots.size());
  for (std::size_t i = 0; i < robots.size(); ++i) targets_[i] = robots[i].target;
}

}  // namespace vipro::physics
