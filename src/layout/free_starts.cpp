#include "vipro/physics/free_starts.hpp"

#include <cmath>
#include <cstdio>
#include <vector>

#include "vipro/physics/arena.hpp"
#include "vipro/physics/mapping.hpp"
#include "vipro/physics/obstacles.hpp"

namespace vipro::physics {

namespace {

// beyond this many robots the pairwise overlap check is skipped (it is O(N²) per round), as in
// check_layout's
constexpr std::int32_t max_pairwise = 4000;

// why robot i's start does not fit ("" when it does): checked against the obstacles, the walls
// of the arena fitted round the current starts, the robots numbered before it and every robot whose
// start a [[robot]] table fixes (it cannot be drawn again: the drawn one moves), each closer than
// the distance from which the bodies (Box2D's skins counted) may touch whichever way they face:
// a robot that touches nothing facing +x could still touch a neighbour on its first turn
std::string misfit(std::int32_t i, std::span<const Vec2> starts, std::span<const char> fixed, const PhysicsDef& physics,
                   const RobotsDef& robots, const Arena& arena) {
  const Vec2 s = starts[static_cast<std::size_t>(i)];
  for (std::size_t q = 0; q < physics.obstacles.size(); ++q)
    if (distance_to(physics.obstacles[q], s) < wall_touch_distance(robots, physics.obstacles[q].shape == ObstacleShape::circle))
      return "on obstacle " + std::to_string(q);
  const double wall = wall_touch_distance(robots, false);
  if (s.x - wall < arena.min_x || s.x + wall > arena.max_x || s.y - wall < arena.min_y || s.y + wall > arena.max_y)
    return "across or against the arena's walls";
  if (starts.size() > static_cast<std::size_t>(max_pairwise)) return "";
  const double apart = touch_distance(robots);
  for (std::int32_t j = 0; j < static_cast<std::int32_t>(starts.size()); ++j) {
    if (j == i || (j > i && !fixed[static_cast<std::size_t>(j)])) continue;
    const Vec2 o = starts[static_cast<std::size_t>(j)];
    if (std::hypot(s.x - o.x, s.y - o.y) < apart) return "on robot " + std::to_string(j);
  }
  return "";
}

}  // namespace

std::string free_starts(const PhysicsDef& physics, const RobotsDef& robots, std::int32_t agents, std::span<double> x0,
                        const FreeStartDraw& draw) {
  const TargetMap map(robots, agents);
  const auto n = static_cast<std::size_t>(agents);
  const std::size_t dims = n == 0 ? 1 : x0.size() / n;
  auto start_of = [&](std::size_t i) { return map.start(static_cast<std::int32_t>(i), x0[i], x0[(dims - 1) * n + i]); };
  std::vector<Vec2> starts(n);
  for (std::size_t i = 0; i < n; ++i) starts[i] = start_of(i);
  std::vector<std::int32_t> tries(n, 0);
  // a [[robot]] start: the table's checks (src/scene) refuse it against walls, obstacles and the
  // other tables; the drawn robots give way to it
  std::vector<char> fixed(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const RobotPlan* plan = robots.plan(static_cast<std::int32_t>(i));
    fixed[i] = plan && plan->start ? 1 : 0;
  }
  // rounds until every start fits: the arena may be fitted round the starts, so it is fitted
  // again after each round's redraws
  for (bool moved = true; moved;) {
    moved = false;
    const Arena arena = fit_arena(physics, robots, map.arena_points(starts));
    for (std::size_t i = 0; i < n; ++i) {
      if (fixed[i]) continue;
      const std::string why = misfit(static_cast<std::int32_t>(i), starts, fixed, physics, robots, arena);
      if (why.empty()) continue;
      if (tries[i] == max_start_tries) {
        char buf[300];
        std::snprintf(buf, sizeof buf,
                      "robots.start = \"free\": robot %zu found no free start in %d draws from initial.low .. "
                      "initial.high (the last at (%.4g, %.4g) m, %s); give the robots more room: a wider "
                      "initial range, a larger robots.scale or fewer obstacles",
                      i, max_start_tries, starts[i].x, starts[i].y, why.c_str());
        return buf;
      }
      ++tries[i];
      for (std::size_t c = 0; c < dims; ++c) {
        // keyed by (robot, coordinate) and the try: the same redraw whatever else was redrawn
        const double u = draw.uniform(i * dims + c, static_cast<std::uint64_t>(tries[i]));
        x0[c * n + i] = draw.low + (draw.high - draw.low) * u;
      }
      starts[i] = start_of(i);
      moved = true;
    }
  }
  return "";
}

}  // namespace vipro::physics
