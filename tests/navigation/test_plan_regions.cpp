#include <catch2/catch.hpp>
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

namespace {

const physics::Arena arena{-3.0, -2.0, 3.0, 2.0};

struct Scene {
  physics::PhysicsDef physics;
  physics::RobotsDef robots;
  std::vector<Vec2> starts;
};

// robots navigating to [[robot]] goals (the default disc-free box chassis: reach 0.125 m, clearance 0.155 m)
Scene scene_of(std::vector<physics::Obstacle> obstacles, std::vector<Vec2> starts,
               std::vector<std::vector<Vec2>> goals) {
  Scene s;
  s.physics.obstacles = std::move(obstacles);
  s.robots.controller = physics::ControllerKind::navigate;
  for (std::size_t i = 0; i < starts.size(); ++i) s.robots.plans.push_back({starts[i], 0.0, goals[i]});
  s.starts = std::move(starts);
  return s;
}

physics::UnreachableGoal check(const Scene& s) {
  return physics::unreachable_goal(s.physics, s.robots, arena, s.starts);
}

}  // namespace

TEST_CASE("the regions' verdict is plan()'s on random maps: connected exactly when a path is found",
          "[navigation][planning]") {
  std::int64_t found = 0, refused = 0;
  std::uint64_t k = 0;
  for (int map = 0; map < 40; ++map) {
    std::vector<physics::Obstacle> obstacles;
    for (int q = 0; q < 6; ++q) {  // long thin walls, a few boxes: pens and corridors come about
      double u[5];
      for (double& v : u) v = uniform(k++, 0.0, 1.0);
      const Vec2 c{-2.5 + 5.0 * u[0], -1.5 + 3.0 * u[1]};
      obstacles.push_back(q % 3 == 2 ? physics::make_box(c, 0.2 + 0.8 * u[2], 0.2 + 0.8 * u[3], 3.0 * u[4])
                                     : wall(c, {c.x - 2.5 + 5.0 * u[2], c.y - 2.5 + 5.0 * u[3]}));
    }
    const PlanGrid grid(arena, obstacles, 0.155, 0.1);
    const PlanRegions regions(grid);
    for (int query = 0; query < 30; ++query) {
      double u[4];
      for (double& v : u) v = uniform(k++, 0.0, 1.0);
      const Vec2 a{-2.9 + 5.8 * u[0], -1.9 + 3.8 * u[1]}, b{-2.9 + 5.8 * u[2], -1.9 + 3.8 * u[3]};
      const bool planned = !grid.plan(a, b).empty();
      CHECK(regions.connected(a, b) == planned);
      ++(planned ? found : refused);
    }
  }
  CHECK(found > 100);  // both verdicts are met often
  CHECK(refused > 30);
}

TEST_CASE("goals no path reaches are refused at load: a pen, a wall without a gap, a gap the clearance closes",
          "[navigation][planning][layout]") {
  SECTION("a goal in a closed pen") {
    const auto u = check(
        scene_of(pen({1.5, 0.0}, 0.6, 0.0), {{-2.0, 0.0}, {-2.0, 1.0}}, {{{-1.0, 1.0}}, {{0.0, -1.0}, {1.5, 0.1}}}));
    CHECK(u.robot == 1);
    CHECK(u.goal == 1);
    CHECK_THAT(u.message, Catch::StartsWith("robot 1's goal 1 (1.5, 0.1) m: no path from its goal 0 (0, -1) to it: "
                                            "the goal is enclosed by walls / obstacles") &&
                              Catch::Contains("clearance of 0.155 m"));
  }
  SECTION("a start in a closed pen") {
    const auto u = check(scene_of(pen({1.5, 0.0}, 0.6, 0.0), {{1.5, 0.0}}, {{{-2.0, 0.0}}}));
    CHECK(u.robot == 0);
    CHECK(u.goal == 0);
    CHECK_THAT(u.message, Catch::Contains("no path from its start (1.5, 0) to it: its start is enclosed"));
  }
  SECTION("a wall across the arena, no gap") {
    const auto u = check(scene_of({wall({0.0, -2.0}, {0.0, 2.0})}, {{-2.0, 0.0}}, {{{2.0, 0.0}}}));
    CHECK(u.robot == 0);
    CHECK_THAT(u.message, Catch::Contains("enclosed by walls / obstacles"));
  }
  SECTION("a gap wide enough for the chassis but narrower than twice the clearance") {
    const auto u = check(scene_of(pen({1.5, 0.0}, 0.6, 0.28), {{-2.0, 0.0}}, {{{1.5, 0.0}}}));
    CHECK(u.robot == 0);
    CHECK_THAT(u.message,
               Catch::Contains("every gap between them is narrower than the planner's clearance of 0.155 m") &&
                   Catch::Contains("beyond 0.31 m"));
  }
  SECTION("successive goals: each from the one before") {
    // goal 0 in the pen with the start, goal 1 outside it
    const auto u = check(scene_of(pen({1.5, 0.0}, 0.6, 0.0), {{1.3, 0.0}}, {{{1.7, 0.2}, {-2.0, 0.0}}}));
    CHECK(u.robot == 0);
    CHECK(u.goal == 1);
    CHECK_THAT(u.message, Catch::Contains("no path from its goal 0 (1.7, 0.2) to it: its goal 0 is enclosed"));
  }
}

TEST_CASE("goals a path reaches stay accepted: a gap wide enough, a goal by a wall, other controllers",
          "[navigation][planning][layout]") {
  // through a 0.6 m gap into the pen and out again, one goal 0.14 m from a wall (in a blocked cell:
  // approached from its nearest free cell, as plan() does)
  const Scene open = scene_of(pen({1.5, 0.0}, 0.6, 0.6), {{-2.0, 0.0}}, {{{1.5, 0.0}, {1.5, 0.46}, {-2.0, 1.5}}});
  CHECK(check(open).robot == -1);
  const PlanGrid grid(arena, open.physics.obstacles, plan_clearance(open.robots), open.robots.plan_resolution);
  CHECK(grid.blocked({1.5, 0.46}));
  CHECK_FALSE(grid.plan({1.5, 0.0}, {1.5, 0.46}).empty());

  Scene closed = scene_of(pen({1.5, 0.0}, 0.6, 0.0), {{-2.0, 0.0}}, {{{1.5, 0.0}}});
  REQUIRE(check(closed).robot == 0);
  closed.robots.controller = physics::ControllerKind::direct;  // it plans nothing: stuck, as the verdict says
  CHECK(check(closed).robot == -1);
  closed.robots.controller = physics::ControllerKind::navigate;
  closed.robots.plans[0].goals.clear();  // a robot tracking the consensus: its target moves
  CHECK(check(closed).robot == -1);
}
