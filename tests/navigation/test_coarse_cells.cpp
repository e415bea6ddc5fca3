#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "vipro/navigation/plan_grid.hpp"
#include "vipro/navigation/plan_regions.hpp"
#include "vipro/physics/goal_paths.hpp"
#include "vipro/physics/obstacles.hpp"
#include "test_maps.hpp"

using namespace vipro;
using namespace vipro::navigation;
using namespace vipro::navigation::test_maps;

// Cells wider than twice the clearance (a large arena coarsens them) are blocked by their squares:
// no wall vanishes between their centres, a line of sight never meets an obstacle, and a goal whose
// pen is smaller than a cell is refused at load instead of driven into.

namespace {

std::vector<physics::Obstacle> random_walls(std::uint64_t& k, double span) {
  std::vector<physics::Obstacle> out;
  for (int q = 0; q < 8; ++q) {
    double u[5];
    for (double& v : u) v = uniform(k++, 0.0, 1.0);
    const Vec2 c{span * (u[0] - 0.5), span * (u[1] - 0.5)};
    out.push_back(q % 4 == 3 ? physics::make_box(c, 0.02 + 0.3 * u[2], 0.02 + 0.3 * u[3], 3.0 * u[4])
                             : wall(c, {c.x + span * (u[2] - 0.5), c.y + span * (u[3] - 0.5)}));
  }
  return out;
}

bool meets_any(const std::vector<physics::Obstacle>& obstacles, Vec2 a, Vec2 b) {
  for (const physics::Obstacle& o : obstacles)
    if (physics::segment_distance(o, a, b) <= 0.0) return true;
  return false;
}

}  // namespace

TEST_CASE("coarse cells lose no wall: every point within the clearance of one is in a blocked cell",
          "[navigation][planning]") {
  const physics::Arena arena{-10.0, -10.0, 10.0, 10.0};
  std::uint64_t k = 0;
  for (int map = 0; map < 12; ++map) {
    const auto obstacles = random_walls(k, 18.0);
    const double clearance = 0.05 + 0.1 * uniform(k++, 0.0, 1.0), resolution = map % 2 == 0 ? 0.8 : 0.45;
    const PlanGrid grid(arena, obstacles, clearance, resolution);
    REQUIRE(grid.conservative());
    std::int64_t near = 0;
    for (int probe = 0; probe < 4000; ++probe) {
      const Vec2 p{uniform(k++, -9.99, 9.99), uniform(k++, -9.99, 9.99)};
      double gap = std::min({p.x - arena.min_x, arena.max_x - p.x, p.y - arena.min_y, arena.max_y - p.y});
      for (const physics::Obstacle& o : obstacles) gap = std::min(gap, physics::distance_to(o, p));
      if (gap >= clearance) continue;
      ++near;
      REQUIRE(grid.blocked(p));
    }
    // and points by the walls themselves: on a wall, or up to the clearance off it either way
    for (const physics::Obstacle& o : obstacles) {
      if (o.shape != physics::ObstacleShape::polyline) continue;
      const Vec2 a = o.points[0], b = o.points[1];
      const double len = std::hypot(b.x - a.x, b.y - a.y);
      for (int probe = 0; probe < 200; ++probe) {
        const double t = uniform(k++, 0.0, 1.0), off = uniform(k++, -0.999, 0.999) * clearance;
        const Vec2 p{a.x + t * (b.x - a.x) - off * (b.y - a.y) / len, a.y + t * (b.y - a.y) + off * (b.x - a.x) / len};
        if (std::fabs(p.x) >= 10.0 || std::fabs(p.y) >= 10.0) continue;
        ++near;
        REQUIRE(grid.blocked(p));
      }
    }
    CHECK(near > 1000);
  }
  // the centres alone, on cells as wide, would have lost it: a wall between two rows of centres
  const std::vector<physics::Obstacle> across = {wall({-10.0, 0.4}, {10.0, 0.4})};
  const PlanGrid coarse(arena, across, 0.1, 0.8);
  CHECK(coarse.blocked({3.0, 0.4}));
  CHECK(coarse.plan({3.0, -5.0}, {3.0, 5.0}).empty());
}

TEST_CASE("on coarse cells no line of sight meets an obstacle, and regions still say what plan() finds",
          "[navigation][planning]") {
  const physics::Arena arena{-10.0, -10.0, 10.0, 10.0};
  std::uint64_t k = 1000;
  std::int64_t seen = 0, found = 0, refused = 0;
  for (int map = 0; map < 12; ++map) {
    const auto obstacles = random_walls(k, 18.0);
    const PlanGrid grid(arena, obstacles, 0.1, map % 2 == 0 ? 0.8 : 0.45);
    REQUIRE(grid.conservative());
    const PlanRegions regions(grid);
    for (int query = 0; query < 40; ++query) {
      const Vec2 a{uniform(k++, -9.9, 9.9), uniform(k++, -9.9, 9.9)}, b{uniform(k++, -9.9, 9.9), uniform(k++, -9.9, 9.9)};
      if (grid.visible(a, b)) {
        ++seen;
        REQUIRE_FALSE(meets_any(obstacles, a, b));
      }
      const std::vector<Vec2> way = grid.plan(a, b);
      CHECK(regions.connected(a, b) == !way.empty());
      ++(way.empty() ? refused : found);
      // between the free cells a path keeps clear of every obstacle (its ends may be in blocked cells)
      for (std::size_t w = 0; w + 2 < way.size(); ++w) REQUIRE_FALSE(meets_any(obstacles, way[w], way[w + 1]));
    }
  }
  CHECK(seen > 40);
  CHECK(found > 100);
  CHECK(refused > 20);
}

TEST_CASE("cells over the obstacles only: regions say what plan() finds from points far beyond them, paths clear",
          "[navigation][planning]") {
  const physics::Arena arena{-200.0, -200.0, 200.0, 200.0};  // 64 million cells at 0.05 m: too many
  std::uint64_t k = 5000;
  std::int64_t beyond = 0, found = 0, refused = 0;
  for (int map = 0; map < 6; ++map) {
    auto obstacles = random_walls(k, 8.0);
    for (const physics::Obstacle& o : pen({uniform(k++, -3.0, 3.0), uniform(k++, -3.0, 3.0)}, 1.5, 0.0))
      obstacles.push_back(o);  // a closed pen among them
    const PlanGrid grid(arena, obstacles, 0.155, 0.05);
    REQUIRE(grid.resolution() == 0.05);
    REQUIRE(grid.cells() < 200'000);
    const PlanRegions regions(grid);
    for (int query = 0; query < 25; ++query) {
      auto point = [&] {
        const double scale = uniform(k++, 0.0, 1.0) < 0.5 ? 5.0 : 30.0;  // among the walls, or beyond the cells
        return Vec2{uniform(k++, -scale, scale), uniform(k++, -scale, scale)};
      };
      const Vec2 a = point(), b = point();
      if (grid.covered().min_x > a.x || a.x > grid.covered().max_x || grid.covered().min_y > a.y || a.y > grid.covered().max_y) ++beyond;
      if (grid.visible(a, b)) REQUIRE_FALSE(meets_any(obstacles, a, b));
      const std::vector<Vec2> way = grid.plan(a, b);
      CHECK(regions.connected(a, b) == !way.empty());
      ++(way.empty() ? refused : found);
      for (std::size_t w = 0; w + 2 < way.size(); ++w) REQUIRE_FALSE(meets_any(obstacles, way[w], way[w + 1]));
    }
  }
  CHECK(beyond > 30);
  CHECK(found > 60);
  CHECK(refused > 5);
}

namespace {

struct Large {
  const physics::Arena arena{-2500.0, -2500.0, 2500.0, 2500.0};
  physics::PhysicsDef physics;
  physics::RobotsDef robots;
  const std::vector<Vec2> starts = {{-60.0, 0.0}};

  // a closed 2 x 2 m pen at (40, 0) and a 30 x 30 m room round (0, 0) with a door of `door` m
  explicit Large(double door) {
    robots.controller = physics::ControllerKind::navigate;
    physics.obstacles = pen({40.0, 0.0}, 1.0, 0.0);
    for (const physics::Obstacle& o : pen({0.0, 0.0}, 15.0, door)) physics.obstacles.push_back(o);
  }
  physics::UnreachableGoal check(std::vector<Vec2> goals) {
    robots.plans = {{starts[0], 0.0, std::move(goals)}};
    return physics::unreachable_goal(physics, robots, arena, starts);
  }
  PlanGrid grid() const { return {arena, physics.obstacles, plan_clearance(robots), robots.plan_resolution}; }
  // each goal from the one before: a way is found, and none of its legs meets an obstacle
  void drive(const std::vector<Vec2>& goals) const {
    const PlanGrid g = grid();
    Vec2 from = starts[0];
    for (const Vec2& goal : goals) {
      const std::vector<Vec2> way = g.plan(from, goal);
      REQUIRE_FALSE(way.empty());
      Vec2 at = from;
      for (const Vec2& w : way) {
        REQUIRE_FALSE(meets_any(physics.obstacles, at, w));
        at = w;
      }
      from = goal;
    }
  }
};

}  // namespace

TEST_CASE("a 5000 m arena plans on fine cells over its obstacles: a 2 x 2 m pen is seen, a 1 m door passed",
          "[navigation][planning][layout]") {
  Large large(1.0);
  const PlanGrid grid = large.grid();
  CHECK(grid.resolution() == large.robots.plan_resolution);
  CHECK_FALSE(grid.conservative());
  CHECK(grid.covered().max_x - grid.covered().min_x < 60.0);  // 57 x 31 m, not 5000 x 5000
  CHECK(grid.blocked({40.0, 1.0}));  // the pen's north wall
  CHECK_FALSE(grid.blocked({-60.0, 0.0}));  // beyond the cells: free
  CHECK(grid.blocked({-2499.9, 0.0}));      // but for the arena's wall
  const auto pen = large.check({{40.3, 0.2}});
  CHECK(pen.robot == 0);
  CHECK_THAT(pen.message, Catch::Contains("the goal is enclosed by walls / obstacles"));
  const std::vector<Vec2> tour = {{0.0, 0.0}, {-12.0, 12.0}, {60.0, 0.0}, {0.0, 2000.0}};
  CHECK(large.check(tour).robot == -1);
  large.drive(tour);
}

TEST_CASE("obstacles 3400 m apart coarsen the cells to 1.6 m: blocked conservatively, the pen is refused, not driven into",
          "[navigation][planning][layout]") {
  Large large(12.0);
  large.physics.obstacles.push_back(physics::make_box({2400.0, 2400.0}, 2.0, 2.0, 0.0));
  const PlanGrid coarse = large.grid();
  REQUIRE(coarse.resolution() == Approx(1.6));
  REQUIRE(coarse.conservative());
  const auto pen = large.check({{40.3, 0.2}});
  CHECK(pen.robot == 0);
  CHECK(pen.goal == 0);
  CHECK_THAT(pen.message, Catch::Contains("the goal lies in a blocked cell of the planner's 1.6 m cells") &&
                              Catch::Contains("crosses obstacle") &&
                              Catch::Contains("not robots.plan_resolution 0.05 m, because the ") &&
                              Catch::Contains("2425 x 2425 m region round the obstacles (the cells cover their bounds only)"));
  const std::vector<Vec2> tour = {{0.0, 0.0}, {-10.0, 10.0}, {60.0, 0.0}};
  CHECK(large.check(tour).robot == -1);
  large.drive(tour);

  Large narrow(1.0);  // a door the chassis fits through, shut by coarse cells
  narrow.physics.obstacles.push_back(large.physics.obstacles.back());
  const auto door = narrow.check({{0.0, 0.0}});
  CHECK(door.robot == 0);
  CHECK_THAT(door.message, Catch::Contains("a gap narrower than about 4.173 m is shut"));
}

TEST_CASE("cells over the obstacles reach the arena's wall where they come near it: no way round beyond it",
          "[navigation][planning]") {
  const physics::Arena arena{-2500.0, -2500.0, 2500.0, 2500.0};
  // a wall out from the west wall: the way from south to north of it goes round its east end
  const std::vector<physics::Obstacle> spur = {wall({-2500.0, 0.0}, {-2480.0, 0.0})};
  const PlanGrid west(arena, spur, 0.155, 0.05);
  CHECK(west.covered().min_x == arena.min_x);
  const std::vector<Vec2> way = west.plan({-2490.0, -5.0}, {-2490.0, 5.0});
  REQUIRE(way.size() >= 2);
  Vec2 at{-2490.0, -5.0};
  for (const Vec2& w : way) {
    REQUIRE_FALSE(meets_any(spur, at, w));
    at = w;
  }
  // a wall across the whole arena: 100000 x 9 cells, and no way between its two sides
  const std::vector<physics::Obstacle> across = {wall({-2500.0, 0.0}, {2500.0, 0.0})};
  const PlanGrid split(arena, across, 0.155, 0.05);
  CHECK(split.resolution() == 0.05);
  CHECK(split.covered().min_x == arena.min_x);
  CHECK(split.covered().max_x == arena.max_x);
  const PlanRegions regions(split);
  CHECK_FALSE(regions.connected({100.0, -50.0}, {-100.0, 50.0}));
  CHECK(split.plan({100.0, -50.0}, {-100.0, 50.0}).empty());
  CHECK(regions.connected({100.0, -50.0}, {-1000.0, -70.0}));
}

TEST_CASE("a plan_resolution wider than twice the clearance is blocked conservatively too, and the message says so",
          "[navigation][planning][layout]") {
  physics::PhysicsDef physics;
  physics::RobotsDef robots;
  robots.controller = physics::ControllerKind::navigate;
  robots.plan_resolution = 0.4;  // a 0.155 m clearance: by their centres such cells could lose a wall
  physics.obstacles = pen({2.0, 0.0}, 1.5, 1.0);
  const physics::Arena arena{-6.0, -4.0, 6.0, 4.0};
  const std::vector<Vec2> starts = {{-4.0, 0.0}};
  robots.plans = {{starts[0], 0.0, {{2.0, 0.0}}}};
  const PlanGrid grid(arena, physics.obstacles, plan_clearance(robots), robots.plan_resolution);
  CHECK(grid.conservative());
  const auto u = physics::unreachable_goal(physics, robots, arena, starts);
  CHECK(u.robot == 0);
  CHECK_THAT(u.message, Catch::Contains("robots.plan_resolution 0.4 m is wider than twice the clearance") &&
                            Catch::Contains("a gap narrower than about 1.276 m is shut"));
}
