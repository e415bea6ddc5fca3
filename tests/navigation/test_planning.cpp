#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <vector>

#include "vipro/navigation/assignment.hpp"
#include "vipro/navigation/plan_grid.hpp"
#include "vipro/physics/obstacles.hpp"

using namespace vipro;
using namespace vipro::navigation;

namespace {

// a U open to the left around x = 0: the robot inside it must come out and go round
std::vector<physics::Obstacle> u_shape() {
  return {physics::make_box({0.5, 0.0}, 0.1, 2.0, 0.0), physics::make_box({-0.25, 0.95}, 1.6, 0.1, 0.0),
          physics::make_box({-0.25, -0.95}, 1.6, 0.1, 0.0)};
}

double length(Vec2 start, const std::vector<Vec2>& way) {
  double l = 0.0;
  Vec2 at = start;
  for (const Vec2& w : way) l += std::hypot(w.x - at.x, w.y - at.y), at = w;
  return l;
}

}  // namespace

TEST_CASE("a path around a U-shaped obstacle: in sight leg by leg, clear of the inflated walls, near the shortest",
          "[navigation][planning]") {
  const physics::Arena arena{-3.0, -2.0, 3.0, 2.0};
  const auto obstacles = u_shape();
  const double clearance = 0.15;
  const PlanGrid grid(arena, obstacles, clearance, 0.05);
  const Vec2 start{0.0, 0.0}, goal{1.5, 0.0};
  CHECK_FALSE(grid.visible(start, goal));
  const std::vector<Vec2> way = grid.plan(start, goal);
  REQUIRE(way.size() >= 3);
  CHECK(way.back().x == goal.x);
  CHECK(way.back().y == goal.y);
  Vec2 at = start;
  for (const Vec2& w : way) {
    CHECK(grid.visible(at, w));
    for (int k = 0; k <= 100; ++k) {  // every point of every leg keeps (nearly) the clearance
      const Vec2 p{at.x + (w.x - at.x) * k / 100.0, at.y + (w.y - at.y) * k / 100.0};
      for (const physics::Obstacle& o : obstacles) CHECK(physics::distance_to(o, p) >= clearance - 0.05);
    }
    at = w;
  }
  // nearly the shortest way: out of the U's mouth, over an arm at the clearance, round the far
  // corner: (0, 0) -> (-1.2, 1.15) -> (0.7, 1.15) -> the goal, 4.96 m (rounding the corners is shorter)
  const double around = std::hypot(1.2, 1.15) + 1.9 + std::hypot(0.8, 1.15);
  CHECK(length(start, way) < 1.05 * around);
  CHECK(length(start, way) > 0.9 * around);
  CHECK(grid.plan(start, goal) == way);  // the same query, the same path
}

TEST_CASE("no path out of a closed box, a goal inside an obstacle is approached as near as the clearance allows",
          "[navigation][planning]") {
  const physics::Arena arena{-3.0, -2.0, 3.0, 2.0};
  auto closed = u_shape();
  closed.push_back(physics::make_box({-1.0, 0.0}, 0.1, 2.0, 0.0));
  const PlanGrid boxed(arena, closed, 0.15, 0.05);
  CHECK(boxed.plan({0.0, 0.0}, {2.0, 0.0}).empty());

  const std::vector<physics::Obstacle> pillar = {physics::make_box({1.0, 0.0}, 0.4, 0.4, 0.0)};
  const PlanGrid grid(arena, pillar, 0.15, 0.05);
  const auto way = grid.plan({-1.0, 0.0}, {1.0, 0.0});
  REQUIRE(way.size() >= 2);
  const Vec2 last_free = way[way.size() - 2];
  CHECK(physics::distance_to(pillar[0], last_free) >= 0.15);
  CHECK(physics::distance_to(pillar[0], last_free) < 0.25);
}

TEST_CASE("formation assignment: the least total cost, as brute force finds it", "[navigation][assignment]") {
  std::uint64_t state = 99;
  auto draw = [&] {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) / 9007199254740992.0;
  };
  for (std::size_t n = 1; n <= 7; ++n)
    for (int trial = 0; trial < 20; ++trial) {
      std::vector<double> cost(n * n);
      for (double& c : cost) c = std::floor(draw() * 10.0);  // integers: ties happen
      const auto slot = assign_least_cost(cost, n);
      std::vector<std::int32_t> seen(slot.begin(), slot.end());
      std::sort(seen.begin(), seen.end());
      for (std::size_t i = 0; i < n; ++i) CHECK(seen[i] == static_cast<std::int32_t>(i));  // a permutation
      double got = 0.0;
      for (std::size_t i = 0; i < n; ++i) got += cost[i * n + static_cast<std::size_t>(slot[i])];
      std::vector<std::size_t> p(n);
      std::iota(p.begin(), p.end(), 0);
      double best = 1e300;
      do {
        double total = 0.0;
        for (std::size_t i = 0; i < n; ++i) total += cost[i * n + p[i]];
        best = std::min(best, total);
      } while (std::next_permutation(p.begin(), p.end()));
      CHECK(got == best);
    }
  CHECK_THROWS(assign_least_cost(std::vector<double>(3), 2));
}

TEST_CASE("slots by least squared travel: robots on a circle take the slots in their own direction",
          "[navigation][assignment]") {
  std::vector<Vec2> robots, slots;
  const std::size_t n = 12;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = 6.283185307179586 * static_cast<double>(i) / n;
    robots.push_back({4.0 * std::cos(a), 4.0 * std::sin(a)});
    const double b = 6.283185307179586 * static_cast<double>((i + 5) % n) / n;  // the slots, numbered differently
    slots.push_back({0.8 * std::cos(b), 0.8 * std::sin(b)});
  }
  const auto slot = assign_nearest(robots, slots);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 s = slots[static_cast<std::size_t>(slot[i])];
    CHECK(std::hypot(s.x / 0.8 - robots[i].x / 4.0, s.y / 0.8 - robots[i].y / 4.0) < 1e-9);  // straight in
  }
}
