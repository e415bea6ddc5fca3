#include "vipro/physics/goal_paths.hpp"

#include <cmath>
#include <cstdio>
#include <vector>

#include "vipro/navigation/plan_grid.hpp"
#include "vipro/navigation/plan_regions.hpp"
#include "vipro/physics/obstacles.hpp"

namespace vipro::physics {

namespace {

std::string printed(const char* f, auto... args) {
  char buf[1500];
  std::snprintf(buf, sizeof buf, f, args...);
  return buf;
}

// The planner coarsens robots.plan_resolution when even the obstacles' region (a large arena's
// cells cover only that) needs more cells than its limit; a gap of a few coarse cells then closes,
// and the message says why rather than "no gap" (as it does for cells asked for that coarse)
std::string coarsened(const RobotsDef& robots, const Arena& arena, const navigation::PlanGrid& grid) {
  const double open_gap = 2.0 * navigation::plan_clearance(robots) + (1.0 + std::sqrt(2.0)) * grid.resolution();
  if (!(grid.resolution() > robots.plan_resolution))  // cells that wide asked for
    return grid.conservative()
               ? printed("; robots.plan_resolution %.4g m is wider than twice the clearance, so the cells are "
                         "blocked wherever they come within it of a wall or an obstacle, so that none vanishes: a gap "
                         "narrower than about %.4g m is shut; a finer robots.plan_resolution opens it",
                         grid.resolution(), open_gap)
               : "";
  const Arena& c = grid.covered();
  const bool whole = c.min_x == arena.min_x && c.min_y == arena.min_y && c.max_x == arena.max_x && c.max_y == arena.max_y;
  const std::string what =
      whole ? printed("the %.4g x %.4g m arena", arena.max_x - arena.min_x, arena.max_y - arena.min_y)
            : printed("the %.4g x %.4g m region round the obstacles (the cells cover their bounds only)",
                      c.max_x - c.min_x, c.max_y - c.min_y);
  std::string shut;
  if (grid.conservative())
    shut = printed(", and cells wider than twice the clearance are blocked wherever they come within it of a wall or "
                   "an obstacle, so that none vanishes: a gap narrower than about %.4g m is shut",
                   open_gap);
  return printed(
      "; the planner's cells are %.4g m, not robots.plan_resolution %.4g m, because %s would need more than its "
      "limit of 4 million cells at that size%s; %s plans on finer cells",
      grid.resolution(), robots.plan_resolution, what.c_str(), shut.c_str(),
      whole ? "a smaller arena (physics.arena_width, arena_height)" : "a smaller region (the obstacles closer together)");
}

// plan() drives from a start in a blocked cell to its cell's nearest free one, and from the nearest
// free cell of a goal in a blocked cell to the goal, in straight lines. On fine cells such a leg
// stays on the near side of the wall the point is close to (both its ends are the chassis' reach
// from every obstacle, and each obstacle is convex or made of segments). On conservative cells the
// whole of a small pen is blocked, its nearest free cell outside: the leg must keep the reach from
// every obstacle, or the robot drives into a wall. Empty when it does, else why not.
std::string blocked_leg(const PhysicsDef& physics, const RobotsDef& robots, const navigation::PlanGrid& grid, Vec2 p,
                        const std::string& name) {
  if (!grid.blocked(p)) return "";
  const std::int64_t cell = grid.endpoint(p);
  if (cell < 0) return "";
  const Vec2 free = grid.centre(cell);
  const double reach = body_reach(robots);
  for (std::size_t q = 0; q < physics.obstacles.size(); ++q) {
    const double gap = segment_distance(physics.obstacles[q], free, p);
    if (gap >= reach) continue;
    const std::string how = gap > 0.0 ? printed("passes %.4g m from obstacle %zu, less than the chassis' reach %.4g m",
                                                gap, q, reach)
                                      : printed("crosses obstacle %zu", q);
    return printed(
        "%s lies in a blocked cell of the planner's %.4g m cells, and the straight way between it and the nearest "
        "free cell (%.4g, %.4g) %s: the walls round it are closer together than the cells can tell apart, so the "
        "navigator would drive into them",
        name.c_str(), grid.resolution(), free.x, free.y, how.c_str());
  }
  return "";
}

// Why a and b are apart, for the message: walls with no gap at all, or gaps the clearance closes.
// The same obstacles inflated by a single cell only (a wall still a closed band of cells) tell
// them apart; built only when a goal is refused.
// (from_name: what a is, "its start" or "its goal k - 1")
std::string why_apart(const PhysicsDef& physics, const RobotsDef& robots, const Arena& arena,
                      const navigation::PlanGrid& grid, Vec2 a, Vec2 b, const std::string& from_name) {
  const double clearance = navigation::plan_clearance(robots);
  const navigation::PlanGrid thin(arena, physics.obstacles, grid.resolution(), grid.resolution());
  const navigation::PlanRegions open(thin);
  if (open.connected(a, b))
    return printed(
        "every gap between them is narrower than the planner's clearance of %.4g m on each side (the "
        "chassis' reach %.4g m plus robots.safety_margin %.4g m, on %.4g m cells), so the navigator finds no "
        "way and the robot would never arrive; widen the gap beyond %.4g m (twice the clearance) plus a cell, or lower "
        "robots.safety_margin%s",
        clearance, body_reach(robots), robots.safety_margin, grid.resolution(), 2.0 * clearance,
        coarsened(robots, arena, grid).c_str());
  // which of the two is shut in: the smaller region (the pen), the goal's when they are the same size
  std::vector<std::int64_t> size(static_cast<std::size_t>(open.regions()), 0);
  for (std::int64_t c = 0; c < thin.cells(); ++c)
    if (open.region(c) >= 0) ++size[static_cast<std::size_t>(open.region(c))];
  // when the cells cover the obstacles' region only, a region on its edge goes on beyond it: the open
  const Arena& w = thin.covered();
  if (w.min_x != arena.min_x || w.min_y != arena.min_y || w.max_x != arena.max_x || w.max_y != arena.max_y)
    for (std::int64_t c = 0; c < thin.cells(); ++c) {
      const std::int64_t x = c % thin.columns(), y = c / thin.columns();
      const bool edge = x == 0 || y == 0 || x == thin.columns() - 1 || y == thin.rows() - 1;
      if (edge && open.region(c) >= 0) size[static_cast<std::size_t>(open.region(c))] = thin.cells() + 1;
    }
  auto cells_of = [&](Vec2 p) {
    const std::int64_t c = thin.endpoint(p);
    return c < 0 ? std::int64_t{0} : size[static_cast<std::size_t>(open.region(c))];
  };
  const std::string shut = cells_of(a) < cells_of(b) ? from_name : "the goal";
  return printed(
      "%s is enclosed by walls / obstacles (no gap of more than about a cell of the planner's %.4g m) at "
      "the planner's clearance of %.4g m, so the navigator finds no way and the robot would never arrive%s",
      shut.c_str(), grid.resolution(), clearance, coarsened(robots, arena, grid).c_str());
}

}  // namespace

UnreachableGoal unreachable_goal(const PhysicsDef& physics, const RobotsDef& robots, const Arena& arena,
                                 std::span<const Vec2> starts) {
  if (robots.controller != ControllerKind::navigate || physics.obstacles.empty()) return {};
  bool any = false;
  for (std::size_t i = 0; i < starts.size(); ++i) any = any || robots.has_goals(static_cast<std::int32_t>(i));
  if (!any) return {};
  // as the navigator builds it (navigator.cpp)
  const navigation::PlanGrid grid(arena, physics.obstacles, navigation::plan_clearance(robots), robots.plan_resolution);
  const navigation::PlanRegions regions(grid);
  for (std::size_t i = 0; i < starts.size(); ++i) {
    const auto robot = static_cast<std::int32_t>(i);
    if (!robots.has_goals(robot)) continue;
    const std::vector<Vec2>& goals = robots.plans[i].goals;
    Vec2 from = starts[i];
    for (std::size_t g = 0; g < goals.size(); ++g) {
      if (!regions.connected(from, goals[g])) {
        const std::string name = g == 0 ? "its start" : printed("its goal %zu", g - 1);
        const std::string why = why_apart(physics, robots, arena, grid, from, goals[g], name);
        return {robot, static_cast<std::int32_t>(g),
                printed("robot %d's goal %zu (%.4g, %.4g) m: no path from %s (%.4g, %.4g) to it: %s", robot, g,
                        goals[g].x, goals[g].y, name.c_str(), from.x, from.y, why.c_str())};
      }
      if (!grid.visible(from, goals[g])) {
        const std::string name = g == 0 ? "its start" : printed("its goal %zu", g - 1);
        std::string why = blocked_leg(physics, robots, grid, from, name);
        if (why.empty()) why = blocked_leg(physics, robots, grid, goals[g], "the goal");
        if (!why.empty())
          return {robot, static_cast<std::int32_t>(g),
                  printed("robot %d's goal %zu (%.4g, %.4g) m: no path from %s (%.4g, %.4g) to it: %s%s", robot, g,
                          goals[g].x, goals[g].y, name.c_str(), from.x, from.y, why.c_str(),
                          coarsened(robots, arena, grid).c_str())};
      }
      from = goals[g];
    }
  }
  return {};
}

}  // namespace vipro::physics
