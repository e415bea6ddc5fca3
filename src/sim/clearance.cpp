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

// the closest two centres if closer than `below` (else `below`): sorted along x, a pair is only
// measured while their x gap is below the best so far, so a crowd costs about N log N a row
double ClearanceWatch::closest_pair(std::span<const physics::RobotSample> robots, double below) {
  if (order_.size() != robots.size()) {
    order_.resize(robots.size());
    for (std::size_t i = 0; i < order_.size(); ++i) order_[i] = i;
  }
  auto x = [&](std::size_t i) { return robots[i].pose.x; };
  std::sort(order_.begin(), order_.end(), [&](std::size_t a, std::size_t b) { return x(a) < x(b) || (x(a) == x(b) && a < b); });
  double best = below;
  for (std::size_t a = 0; a < order_.size(); ++a) {
    const physics::Pose& p = robots[order_[a]].pose;
    for (std::size_t b = a + 1; b < order_.size() && x(order_[b]) - p.x < best; ++b) {
      const physics::Pose& q = robots[order_[b]].pose;
      best = std::fmin(best, std::hypot(p.x - q.x, p.y - q.y));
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
