#include "vipro/physics/arena.hpp"

#include <algorithm>
#include <cmath>

#include "vipro/physics/obstacles.hpp"

namespace vipro::physics {

double body_reach(const RobotsDef& robots) {
  return robots.shape == Shape::disc ? robots.radius : std::hypot(robots.length, robots.width) / 2.0;
}

double touch_distance(const RobotsDef& robots) {
  return 2.0 * body_reach(robots) + (robots.shape == Shape::box ? 2.0 * box_skin : 0.0);
}

double wall_touch_distance(const RobotsDef& robots, bool circle_obstacle) {
  return body_reach(robots) + (robots.shape == Shape::box ? box_skin : 0.0) + (circle_obstacle ? 0.0 : box_skin);
}

Arena fit_arena(const PhysicsDef& physics, const RobotsDef& robots, std::span<const Vec2> targets) {
  double lo_x = targets.empty() ? 0.0 : targets[0].x, hi_x = lo_x;
  double lo_y = targets.empty() ? 0.0 : targets[0].y, hi_y = lo_y;
  for (const Vec2& t : targets) {
    lo_x = std::min(lo_x, t.x), hi_x = std::max(hi_x, t.x);
    lo_y = std::min(lo_y, t.y), hi_y = std::max(hi_y, t.y);
  }
  for (const Obstacle& o : physics.obstacles) {  // a fitted arena holds the obstacles too
    const Bounds b = bounds_of(o);
    lo_x = std::min(lo_x, b.min_x), hi_x = std::max(hi_x, b.max_x);
    lo_y = std::min(lo_y, b.min_y), hi_y = std::max(hi_y, b.max_y);
  }
  const double m = physics.arena_margin + body_reach(robots);
  Arena a{lo_x - m, lo_y - m, hi_x + m, hi_y + m};
  const double cx = (lo_x + hi_x) / 2.0, cy = (lo_y + hi_y) / 2.0;
  if (physics.arena_width > 0.0) a.min_x = cx - physics.arena_width / 2.0, a.max_x = cx + physics.arena_width / 2.0;
  if (physics.arena_height > 0.0) a.min_y = cy - physics.arena_height / 2.0, a.max_y = cy + physics.arena_height / 2.0;
  return a;
}

}  // namespace vipro::physics
