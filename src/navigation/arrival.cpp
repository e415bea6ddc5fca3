#include "vipro/navigation/arrival.hpp"

#include <algorithm>
#include <cmath>

namespace vipro::navigation {

double arrival_speed(double rho, const physics::RobotsDef& def) {
  const double decel = def.max_wheel_accel / 2.0, near = 4.0 * def.position_tolerance;
  const double gain = std::sqrt(2.0 * decel / near);
  return std::min({def.max_wheel_speed, std::sqrt(2.0 * decel * rho), gain * rho});
}

physics::WheelCommand arrive(const physics::Pose& pose, physics::Vec2 goal, const physics::RobotsDef& def) {
  const double dx = goal.x - pose.x, dy = goal.y - pose.y;
  const double rho = std::hypot(dx, dy);
  if (rho == 0.0) return {};
  const double alpha = physics::wrap_angle(std::atan2(dy, dx) - pose.theta);
  // far off, go_to's own k_distance · ρ (which the saturation below scales with ω, keeping the
  // curvature go_to drives): only the approach differs
  const double v = std::max(def.k_distance * rho, arrival_speed(rho, def)) * std::cos(alpha);
  const double omega = def.k_heading * physics::fold_bearing(alpha) * std::min(1.0, rho / def.position_tolerance);
  double left = v - omega * def.wheel_base / 2.0, right = v + omega * def.wheel_base / 2.0;
  const double biggest = std::max(std::fabs(left), std::fabs(right));
  if (biggest > def.max_wheel_speed) {  // v and ω saturate together, as go_to's do
    const double s = def.max_wheel_speed / biggest;
    left *= s;
    right *= s;
  }
  return {left, right};
}

}  // namespace vipro::navigation
