#include "vipro/physics/layout.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <tuple>

#include "vipro/physics/arena.hpp"
#include "vipro/physics/goal_paths.hpp"
#include "vipro/physics/mapping.hpp"
#include "vipro/physics/obstacles.hpp"
#include "vipro/physics/shape_limits.hpp"
#include "vipro/physics/unknown_cells.hpp"

namespace vipro::physics {

namespace {

// beyond this many robots the pairwise slot check is skipped (it is O(N²))
constexpr std::int32_t max_pairwise = 4000;

std::string format(const char* f, auto... args) {
  char buf[400];
  std::snprintf(buf, sizeof buf, f, args...);
  return buf;
}

// the two robots whose slots (lanes or formation offsets) lie closest, and how far apart
struct Closest {
  std::int32_t i = -1, j = -1;
  double distance = std::numeric_limits<double>::infinity();
};

// only robots that hold formation targets: a robot with [[robot]] goals drives to them instead
Closest closest_slots(const RobotsDef& robots, const TargetMap& map) {
  Closest c;
  const std::int32_t n = map.robots();
  for (std::int32_t i = 0; i < n; ++i)
    for (std::int32_t j = i + 1; j < n; ++j) {
      if (robots.has_goals(i) || robots.has_goals(j)) continue;
      const Vec2 a = map.offset(i), b = map.offset(j);
      const double d = std::hypot(a.x - b.x, a.y - b.y);
      if (d < c.distance) c = {i, j, d};
    }
  return c;
}

void check_slots(const RobotsDef& robots, const TargetMap& map, std::vector<std::string>& warnings) {
  if (map.robots() < 2 || map.robots() > max_pairwise) return;
  const Closest c = closest_slots(robots, map);
  if (robots.mapping == Mapping::lanes) {
    const double across = robots.shape == Shape::disc ? 2.0 * robots.radius : robots.width;
    if (robots.lane_spacing < across)
      warnings.push_back(format("robots.lane_spacing = %.4g m is below the chassis' width %.4g m: robots on "
                                "neighbouring lanes overlap and will collide",
                                robots.lane_spacing, across));
    return;
  }
  const double size = 2.0 * body_reach(robots);
  if (c.i >= 0 && c.distance < size)
    warnings.push_back(format("robots %d and %d are sent to formation slots %.4g m apart, below the chassis' size "
                              "%.4g m (%s): where the robots meet their footprints overlap, so they cannot all reach "
                              "their targets; raise robots.formation_spacing or choose another formation",
                              c.i, c.j, c.distance, size,
                              robots.shape == Shape::disc ? "its diameter" : "its diagonal"));
}

// robots with [[robot]] goals whose last goals are closer than a footprint cannot both stand at
// them: one never arrives, and the run would only say STUCK (a tester gave three robots one goal)
void check_last_goals(const RobotsDef& robots, std::int32_t agents, std::vector<std::string>& warnings) {
  if (agents < 2 || agents > max_pairwise) return;
  const double size = 2.0 * body_reach(robots);
  std::int32_t pairs = 0, a = -1, b = -1;
  double apart = 0.0;
  for (std::int32_t i = 0; i < agents; ++i) {
    if (!robots.has_goals(i)) continue;
    const Vec2 p = robots.plans[static_cast<std::size_t>(i)].goals.back();
    for (std::int32_t j = i + 1; j < agents; ++j) {
      if (!robots.has_goals(j)) continue;
      const Vec2 q = robots.plans[static_cast<std::size_t>(j)].goals.back();
      const double d = std::hypot(p.x - q.x, p.y - q.y);
      if (d < size && pairs++ == 0) a = i, b = j, apart = d;
    }
  }
  if (pairs > 0)
    warnings.push_back(format("%d pairs of robots end at goals closer than the chassis' size %.4g m (robots %d and %d "
                              "first, %.4g m apart): both cannot stand there, so one of each pair never arrives; "
                              "move their last goals apart",
                              pairs, size, a, b, apart));
}

// the state each coordinate can reach: a convex update keeps it in the initial states' range
struct Range {
  double lo = 0.0, hi = 0.0;
};

Range range_of(std::span<const double> v) {
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  return {*lo, *hi};
}

// robots in the plane start where their states put them (plus the slot, with assignment "fixed"):
// random initial states can put two on top of each other, whose first contact is then Box2D
// pushing them apart (the formation's slots are checked apart from this)
void check_starts(std::span<const Vec2> starts, const RobotsDef& robots, std::vector<std::string>& warnings) {
  // every robot starts facing +x: two boxes overlap when both their x and y gaps are below the
  // chassis' length and width, two discs when they are closer than a diameter
  auto overlap = [&](Vec2 p, Vec2 q) {
    if (robots.shape == Shape::disc) return std::hypot(p.x - q.x, p.y - q.y) < 2.0 * robots.radius;
    return std::fabs(p.x - q.x) < robots.length && std::fabs(p.y - q.y) < robots.width;
  };
  std::int32_t pairs = 0;
  std::size_t a = 0, b = 0;
  auto placed = [&](std::size_t i) { return robots.plan(static_cast<std::int32_t>(i)) && robots.plans[i].start; };
  for (std::size_t i = 0; i < starts.size(); ++i)
    for (std::size_t j = i + 1; j < starts.size(); ++j)  // a [[robot]] start overlapping is an error (check_plans)
      if (!placed(i) && !placed(j) && overlap(starts[i], starts[j]) && pairs++ == 0) a = i, b = j;
  if (pairs > 0)
    warnings.push_back(format("%d pairs of robots start on top of each other (robots %zu and %zu first, %.3g m "
                              "apart): Box2D pushes them apart at the start, a contact each; spread the initial "
                              "states or raise robots.scale",
                              pairs, a, b, std::hypot(starts[a].x - starts[b].x, starts[a].y - starts[b].y)));
}

// what a message calls obstacle q: the map's boxes come after the [[obstacle]] tables, and the user
// knows them as the map's walls (its occupied cells), not by a number the scene never gives
std::string obstacle_name(const PhysicsDef& physics, std::size_t q) {
  const std::size_t first_map_box = physics.obstacles.size() - (physics.map ? static_cast<std::size_t>(physics.map->boxes) : 0);
  if (q < first_map_box) return format("obstacle %zu", q);
  const Bounds b = bounds_of(physics.obstacles[q]);
  return format("a wall of the map (its occupied cells at x %.4g .. %.4g, y %.4g .. %.4g m)", b.min_x, b.max_x, b.min_y,
                b.max_y);
}

// a point off the map's image: the map draws the room the robots move in, and beyond its edges it
// says nothing (no walls, no free cells)
bool outside_map(const PhysicsDef& physics, Vec2 p) {
  if (!physics.map) return false;
  const MapInfo& m = *physics.map;
  const double max_x = m.origin_x + m.width * m.resolution, max_y = m.origin_y + m.height * m.resolution;
  return !(p.x >= m.origin_x && p.x <= max_x && p.y >= m.origin_y && p.y <= max_y);
}

std::string outside_map_message(const PhysicsDef& physics, const std::string& what, Vec2 p) {
  const MapInfo& m = *physics.map;
  return format("%s (%.4g, %.4g) m is outside the map %s (x %.4g .. %.4g, y %.4g .. %.4g m): the robots move in the "
                "room it draws; put it on one of its free cells",
                what.c_str(), p.x, p.y, m.image.c_str(), m.origin_x, m.origin_x + m.width * m.resolution, m.origin_y,
                m.origin_y + m.height * m.resolution);
}

bool outside(const Arena& arena, Vec2 p, double reach) {
  return p.x - reach < arena.min_x || p.x + reach > arena.max_x || p.y - reach < arena.min_y || p.y + reach > arena.max_y;
}

// the first obstacle p's robot would touch (closer than wall_touch_distance), or -1
std::int32_t obstacle_touched(const PhysicsDef& physics, const RobotsDef& robots, Vec2 p, double& gap, double& touch) {
  for (std::size_t q = 0; q < physics.obstacles.size(); ++q) {
    touch = wall_touch_distance(robots, physics.obstacles[q].shape == ObstacleShape::circle);
    if ((gap = distance_to(physics.obstacles[q], p)) < touch) return static_cast<std::int32_t>(q);
  }
  return -1;
}

// a [[robot]] start whose centre lies closer than touch_distance to another robot's start (whichever
// way the two face; a box's Box2D skin touches before the box does): pairs found along x sorted, so
// thousands of robots stay cheap
void check_start_overlaps(const RobotsDef& robots, std::span<const Vec2> starts, LayoutReport& r) {
  const double diameter = touch_distance(robots);
  std::vector<std::size_t> order(starts.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return starts[a].x < starts[b].x || (starts[a].x == starts[b].x && a < b);
  });
  auto placed = [&](std::size_t i) { return i < robots.plans.size() && robots.plans[i].start.has_value(); };
  std::size_t best_i = 0, best_j = 0;
  bool found = false;
  for (std::size_t a = 0; a < order.size(); ++a)
    for (std::size_t b = a + 1; b < order.size() && starts[order[b]].x - starts[order[a]].x < diameter; ++b) {
      const std::size_t i = std::max(order[a], order[b]), j = std::min(order[a], order[b]);
      if (!placed(i) && !placed(j)) continue;  // two starts of the consensus: a warning (check_starts)
      const std::size_t at = placed(i) ? i : j, other = at == i ? j : i;
      if (std::hypot(starts[i].x - starts[j].x, starts[i].y - starts[j].y) >= diameter) continue;
      if (!found || at < best_i || (at == best_i && other < best_j)) best_i = at, best_j = other, found = true;
    }
  if (!found) return;
  const Vec2 a = starts[best_i], b = starts[best_j];
  r.robot = static_cast<std::int32_t>(best_i), r.robot_key = "start", r.goal_index = -1;
  const std::string skin = robots.shape == Shape::box ? format(" plus Box2D's %.4g m skin on each box", box_skin) : "";
  r.error = format("robot %zu starts at (%.4g, %.4g) m, %.4g m from robot %zu's start (%.4g, %.4g), closer than the "
                   "chassis' bounding diameter %.4g m%s: their bodies may touch",
                   best_i, a.x, a.y, std::hypot(a.x - b.x, a.y - b.y), best_j, b.x, b.y, 2.0 * body_reach(robots),
                   skin.c_str());
}

// [[robot]] starts and goals: inside the walls, off the obstacles, and no start overlapping another
// robot's (centres closer than touch_distance, whichever way they face)
void check_plans(const PhysicsDef& physics, const RobotsDef& robots, const Arena& arena, std::span<const Vec2> starts,
                 LayoutReport& r) {
  const double reach = body_reach(robots);
  auto fail = [&](std::int32_t i, const char* key, std::int32_t goal, std::string message) {
    r.robot = i, r.robot_key = key, r.goal_index = goal, r.error = std::move(message);
  };
  auto check_point = [&](std::int32_t i, const char* key, std::int32_t goal, Vec2 p) {
    const std::string what = goal < 0 ? std::string(key) : format("goal %d", goal);  // goal: `goal` or `goals`' entry
    // the arena's walls are Box2D edges, with a skin: a body within it touches them
    const double wall = wall_touch_distance(robots, false);
    double gap = 0.0, touch = 0.0;
    if (outside_map(physics, p)) {
      fail(i, key, goal, outside_map_message(physics, format("robot %d's %s", i, what.c_str()), p));
    } else if (outside(arena, p, wall)) {
      fail(i, key, goal, format("robot %d's %s (%.4g, %.4g) m is outside, across or against the walls of the arena (x %.4g .. "
                                "%.4g, y %.4g .. %.4g; a robot reaches %.4g m from its centre, and touches a wall from "
                                "%.4g m with Box2D's skins)",
                                i, what.c_str(), p.x, p.y, arena.min_x, arena.max_x, arena.min_y, arena.max_y, reach, wall));
    } else if (const std::int32_t q = obstacle_touched(physics, robots, p, gap, touch); q >= 0) {
      fail(i, key, goal, format("robot %d's %s (%.4g, %.4g) m is %.4g m from %s, less than its reach %.4g m plus "
                                "Box2D's skins (%.4g m): inside or against it",
                                i, what.c_str(), p.x, p.y, gap, obstacle_name(physics, static_cast<std::size_t>(q)).c_str(),
                                reach, touch));
    }
    return r.robot >= 0;
  };
  for (std::int32_t i = 0; i < static_cast<std::int32_t>(robots.plans.size()); ++i) {
    const RobotPlan& p = robots.plans[static_cast<std::size_t>(i)];
    if (p.start && check_point(i, "start", -1, *p.start)) return;
    for (std::size_t g = 0; g < p.goals.size(); ++g)
      if (check_point(i, "goals", static_cast<std::int32_t>(g), p.goals[g])) return;
  }
  check_start_overlaps(robots, starts, r);
}

// Robots on the map's unknown (grey) cells: a warning, since Box2D and the planner treat them as
// floor (unknown_cells.hpp). One for the [[robot]] starts and goals, at the first one's key, and one
// for the starts the initial states give, at [physics.map].
void check_unknown_cells(const PhysicsDef& physics, const RobotsDef& robots, std::span<const Vec2> starts,
                         LayoutReport& r) {
  if (!physics.map || !physics.map->unknown) return;
  const std::string advice = format(
      "no wall is there, and the robots drive across such cells, but the map %s does not "
      "say there is floor; paint the cells free (white) in the image or raise "
      "physics.map.free_threshold",
      physics.map->image.c_str());
  LayoutReport::Located first;
  std::int32_t placed = 0, drawn = 0, drawn_first = -1;
  for (std::size_t i = 0; i < starts.size(); ++i) {
    const auto robot = static_cast<std::int32_t>(i);
    const RobotPlan* plan = robots.plan(robot);
    auto note = [&](const char* key, std::int32_t goal, Vec2 p) {
      if (!on_unknown_cell(physics, p) || placed++ > 0) return;
      const std::string what = goal < 0 ? std::string(key) : format("goal %d", goal);
      first = {robot, key, goal,
               format("robot %d's %s (%.4g, %.4g) m is on an unknown (grey) cell of the map: ", robot, what.c_str(),
                      p.x, p.y)};
    };
    if (plan && plan->start)
      note("start", -1, *plan->start);
    else if (on_unknown_cell(physics, starts[i]) && drawn++ == 0)
      drawn_first = robot;
    if (plan)
      for (std::size_t g = 0; g < plan->goals.size(); ++g) note("goals", static_cast<std::int32_t>(g), plan->goals[g]);
  }
  if (placed > 0) {
    first.message += advice;
    if (placed > 1) first.message += format(" (%d [[robot]] starts and goals are on unknown cells)", placed);
    r.located_warnings.push_back(std::move(first));
  }
  if (drawn > 0) {
    const Vec2 s = starts[static_cast<std::size_t>(drawn_first)];
    r.located_warnings.push_back(
        {-1, "", -1,
         format("physics.map: %d robots start on unknown (grey) cells of the map (robot %d first, at "
                "(%.4g, %.4g) m, where its initial state puts it): %s",
                drawn, drawn_first, s.x, s.y, advice.c_str())});
  }
}

}  // namespace

LayoutReport check_layout(const PhysicsDef& physics, const RobotsDef& robots, std::int32_t agents,
                          std::span<const double> x0) {
  LayoutReport r;
  const TargetMap map(robots, agents);
  const bool two_d = robots.mapping == Mapping::plane;
  const auto n = static_cast<std::size_t>(agents);
  const std::span<const double> xs = x0.subspan(0, n);
  const std::span<const double> ys = two_d ? x0.subspan(n, n) : xs;
  std::vector<Vec2> starts;
  for (std::int32_t i = 0; i < agents; ++i)
    starts.push_back(map.start(i, xs[static_cast<std::size_t>(i)], ys[static_cast<std::size_t>(i)]));
  const Arena arena = fit_arena(physics, robots, map.arena_points(starts));
  const double reach = body_reach(robots);

  // Box2D computes in single precision: beyond ±1e6 m (the scene's bound on coordinates) its
  // positions lose centimetres, and past 3.4e38 they are infinite, which it asserts on
  for (std::int32_t i = 0; i < agents; ++i) {
    const Vec2 s = starts[static_cast<std::size_t>(i)];
    if (!(std::fabs(s.x) <= 1e6 && std::fabs(s.y) <= 1e6)) {
      r.error_key = "start";  // the scene names the key the starts come from
      r.error = format("robot %d would start at (%.4g, %.4g) m, beyond ±1e6 m, where Box2D's single "
                       "precision cannot place it; keep the initial states and robots.scale smaller",
                       i, s.x, s.y);
      return r;
    }
  }
  // the walls as Box2D gets them (four segments between the arena's corners, in float)
  for (const auto& [key, a, b] : {std::tuple{"arena_width", Vec2{arena.min_x, arena.min_y}, Vec2{arena.max_x, arena.min_y}},
                                  std::tuple{"arena_height", Vec2{arena.min_x, arena.min_y}, Vec2{arena.min_x, arena.max_y}}})
    if (const std::string p = edge_problem(a, b); !p.empty()) {
      r.error_key = key;
      r.error = "physics." + std::string(key) + ": a wall of the arena: " + p;
      return r;
    }

  check_plans(physics, robots, arena, starts, r);  // first: its errors are at the [[robot]] table's own keys
  if (!r.error.empty()) return r;

  // a start inside or beyond a wall: Box2D would push the robot out through the wall
  for (std::int32_t i = 0; i < agents; ++i) {
    const Vec2 s = starts[static_cast<std::size_t>(i)];
    const bool out_x = s.x - reach < arena.min_x || s.x + reach > arena.max_x;
    const bool out_y = s.y - reach < arena.min_y || s.y + reach > arena.max_y;
    if (out_x || out_y) {
      r.error_key = out_x ? "arena_width" : "arena_height";
      r.error = format("physics.%s: robot %d starts at (%.4g, %.4g) m, %s the walls of the %.4g x %.4g m arena "
                       "(x %.4g .. %.4g, y %.4g .. %.4g; a robot reaches %.4g m from its centre); make the arena "
                       "larger, or 0 to fit it around the robots",
                       r.error_key.c_str(), i, s.x, s.y, "outside or across", arena.max_x - arena.min_x,
                       arena.max_y - arena.min_y, arena.min_x, arena.max_x, arena.min_y, arena.max_y, reach);
      return r;
    }
  }

  // a start off the map: outside the room it draws (a [[robot]] start is checked above, at its key)
  for (std::int32_t i = 0; i < agents; ++i)
    if (const Vec2 s = starts[static_cast<std::size_t>(i)]; outside_map(physics, s)) {
      r.error_key = "map";
      r.error = "physics.map: " + outside_map_message(physics, format("robot %d's start", i), s) +
                " (its start comes from its initial state: move the map's origin, or robots.origin_x/origin_y, "
                "robots.scale or the initial states)";
      return r;
    }

  // obstacles: inside a fixed arena, and no robot starting on one
  for (std::size_t q = 0; q < physics.obstacles.size(); ++q) {
    const Obstacle& o = physics.obstacles[q];
    const Bounds b = bounds_of(o);
    if ((physics.arena_width > 0.0 && (b.min_x < arena.min_x || b.max_x > arena.max_x)) ||
        (physics.arena_height > 0.0 && (b.min_y < arena.min_y || b.max_y > arena.max_y))) {
      r.obstacle = static_cast<std::int32_t>(q);
      r.error = format("%s reaches x %.4g .. %.4g, y %.4g .. %.4g m, outside the arena (x %.4g .. %.4g, "
                       "y %.4g .. %.4g)", obstacle_name(physics, q).c_str(), b.min_x, b.max_x, b.min_y, b.max_y, arena.min_x, arena.max_x, arena.min_y,
                       arena.max_y);
      return r;
    }
    for (std::int32_t i = 0; i < agents; ++i) {
      const Vec2 s = starts[static_cast<std::size_t>(i)];
      const double gap = distance_to(o, s);
      if (gap < reach) {
        r.obstacle = static_cast<std::int32_t>(q);
        r.error = format("robot %d starts at (%.4g, %.4g) m, %.4g m from %s, less than its reach %.4g m: "
                         "a robot cannot start inside an obstacle or a wall of the map; move it or the robot's initial state",
                         i, s.x, s.y, gap, obstacle_name(physics, q).c_str(), reach);
        return r;
      }
    }
  }

  // last of the errors: the navigator's grid is the costliest check, and the starts are valid now
  if (const UnreachableGoal u = unreachable_goal(physics, robots, arena, starts); u.robot >= 0) {
    r.robot = u.robot, r.robot_key = "goals", r.goal_index = u.goal, r.error = u.message;
    return r;
  }

  check_slots(robots, map, r.warnings);
  check_last_goals(robots, agents, r.warnings);
  check_unknown_cells(physics, robots, starts, r);
  if (two_d) check_starts(starts, robots, r.warnings);

  // where the targets can go: each state stays in the initial range under a convex update
  const Range rx = range_of(xs), ry = range_of(ys);
  std::int32_t outside = 0, first = -1;
  for (std::int32_t i = 0; i < agents; ++i) {
    if (robots.has_goals(i)) continue;  // it drives to its goals, checked above
    const Vec2 lo = map.target(i, rx.lo, ry.lo), hi = map.target(i, rx.hi, ry.hi);
    const bool out = std::min(lo.x, hi.x) - reach < arena.min_x || std::max(lo.x, hi.x) + reach > arena.max_x ||
                     (two_d && (std::min(lo.y, hi.y) - reach < arena.min_y || std::max(lo.y, hi.y) + reach > arena.max_y));
    if (out && outside++ == 0) first = i;
  }
  if (outside > 0)
    r.warnings.push_back(format("the targets of %d robots (robot %d first) can lie outside the arena: the consensus "
                                "moves them within the initial states' range plus each robot's formation slot; "
                                "raise physics.arena_margin or the arena's size",
                                outside, first));

  // the wheel servo: force = wheel_gain · (set - speed) on half the mass, one explicit step of dt
  const double dt = physics.period / physics.substeps;
  const double servo = robots.wheel_gain * dt / robots.mass;
  if (servo >= 1.0)
    r.warnings.push_back(format("the wheel servo overshoots every Box2D step: wheel_gain · dt / mass = %.4g >= 1 "
                                "(dt = period / substeps = %.4g s, mass %.4g kg), so the robots shake and bounce; "
                                "raise robots.mass or physics.substeps, or lower robots.wheel_gain",
                                servo, dt, robots.mass));
  return r;
}

}  // namespace vipro::physics
