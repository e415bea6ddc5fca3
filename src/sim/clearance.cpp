#include "clearance.hpp"

#include <algorithm>
#include <cmath>

namespace vipro::sim::detail {

ClearanceWatch::ClearanceWatch(const physics::PhysicsDef& physics, const physics::RobotsDef& robots,
                               const physics::Arena& arena)
    : physics_(physics), arena_(arena), reach_(physics::body_reach(robots)) {
  for (const physics::Obstacle& o : physics.obstacles) bounds_.push_back(physics::bounds_of(o));
}

void ClearanceWatch::observe(std::span<const physics::RobotSample> robots) {
  min_pair_ = std::fmin(min_pair_, closest_pair(robots, min_pair_));
  for (const physics::RobotSample& r : robots) min_wall_ = std::fmin(min_wall_, nearest_wall({r.pose.x, r.pose.y}, min_wall_));
}

// the closest two centres if closer than `below` (else `below`): along x, a pair is only measured
// while their x gap is below the best so far. The order is kept from row to row and mended by
// insertion (robots move little in a period), so a crowd costs about N a row, on compact copies
double ClearanceWatch::closest_pair(std::span<const physics::RobotSample> robots, double below) {
  const std::size_t n = robots.size();
  xs_.resize(n), ys_.resize(n);
  for (std::size_t i = 0; i < n; ++i) xs_[i] = robots[i].pose.x, ys_[i] = robots[i].pose.y;
  auto before = [&](std::size_t a, std::size_t b) { return xs_[a] < xs_[b] || (xs_[a] == xs_[b] && a < b); };
  if (order_.size() != n) {  // the first row: sorted from scratch
    order_.resize(n);
    for (std::size_t i = 0; i < n; ++i) order_[i] = i;
    std::sort(order_.begin(), order_.end(), before);
  }
  for (std::size_t k = 1; k < n; ++k)
    for (std::size_t j = k; j > 0 && before(order_[j], order_[j - 1]); --j) std::swap(order_[j], order_[j - 1]);
  double best = below;
  for (std::size_t a = 0; a < n; ++a) {
    const std::size_t i = order_[a];
    for (std::size_t b = a + 1; b < n && xs_[order_[b]] - xs_[i] < best; ++b) {
      const std::size_t j = order_[b];
      // robots in one column share x: skip on y first, and call hypot (the reported value) only
      // for a pair the squares say may be closer (a hair of slack, so no last-bit winner is missed)
      const double dx = xs_[i] - xs_[j], dy = ys_[i] - ys_[j];
      if (std::fabs(dy) >= best || dx * dx + dy * dy > best * best * (1.0 + 1e-9)) continue;
      best = std::fmin(best, std::hypot(dx, dy));
    }
  }
  return best;
}

// the distance from p to the nearest wall or obstacle if below `below` (else `below`); an obstacle
// whose bounding box is no nearer is skipped
double ClearanceWatch::nearest_wall(physics::Vec2 p, double below) const {
  double best = std::fmin(below, std::fmin(std::fmin(p.x - arena_.min_x, arena_.max_x - p.x),
                                           std::fmin(p.y - arena_.min_y, arena_.max_y - p.y)));
  for (std::size_t q = 0; q < bounds_.size(); ++q) {
    const physics::Bounds& b = bounds_[q];
    const double dx = std::fmax(0.0, std::fmax(b.min_x - p.x, p.x - b.max_x));
    const double dy = std::fmax(0.0, std::fmax(b.min_y - p.y, p.y - b.max_y));
    if (std::hypot(dx, dy) >= best) continue;
    best = std::fmin(best, physics::distance_to(physics_.obstacles[q], p));
  }
  return best;
}

}  // namespace vipro::sim::detail
