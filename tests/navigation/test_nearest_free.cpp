#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <vector>

#include "vipro/navigation/plan_grid.hpp"
#include "vipro/physics/obstacles.hpp"
#include "test_maps.hpp"

using namespace vipro;
using namespace vipro::navigation;
using namespace vipro::navigation::test_maps;

namespace {

// The reference: the planner's former lookup, a breadth-first search over the 4-neighbours (+x, -x,
// +y, -y) with a visited array over the whole grid, the first free cell it takes off its queue
std::int64_t breadth_first_free(const PlanGrid& grid, std::int64_t cell) {
  const std::int64_t cols = grid.columns(), rows = grid.rows();
  std::vector<std::uint8_t> seen(static_cast<std::size_t>(grid.cells()), 0);
  std::deque<std::int64_t> queue{cell};
  seen[static_cast<std::size_t>(cell)] = 1;
  while (!queue.empty()) {
    const std::int64_t c = queue.front();
    queue.pop_front();
    if (!grid.blocked_cell(c)) return c;
    const std::int64_t x = c % cols, y = c / cols;
    const std::int64_t next[4][2] = {{x + 1, y}, {x - 1, y}, {x, y + 1}, {x, y - 1}};
    for (const auto& q : next) {
      if (q[0] < 0 || q[1] < 0 || q[0] >= cols || q[1] >= rows) continue;
      const std::int64_t n = q[1] * cols + q[0];
      if (!seen[static_cast<std::size_t>(n)]) seen[static_cast<std::size_t>(n)] = 1, queue.push_back(n);
    }
  }
  return -1;
}

// the cell a point of the arena lies in, as the grid counts them
std::int64_t cell_of(const PlanGrid& grid, const physics::Arena& arena, Vec2 p) {
  const auto x = static_cast<std::int64_t>((p.x - arena.min_x) / grid.resolution());
  const auto y = static_cast<std::int64_t>((p.y - arena.min_y) / grid.resolution());
  return y * grid.columns() + x;
}

}  // namespace

TEST_CASE("the nearest free cell is the breadth-first search's on random grids, ties and edges alike",
          "[navigation][planning]") {
  const physics::Arena arena{-2.0, -1.5, 2.0, 1.5};
  std::uint64_t k = 0;
  std::int64_t far = 0, by_edge = 0;
  for (int map = 0; map < 60; ++map) {
    // many small boxes and discs, dense enough that blocked patches of every shape come about (and
    // some maps blocked almost wholly, by a clearance up to 0.6 m)
    std::vector<physics::Obstacle> obstacles;
    const int count = 4 + map % 20;
    for (int q = 0; q < count; ++q) {
      double u[5];
      for (double& v : u) v = uniform(k++, 0.0, 1.0);
      const Vec2 c{-2.0 + 4.0 * u[0], -1.5 + 3.0 * u[1]};
      if (q % 2 == 0) {
        obstacles.push_back(physics::make_box(c, 0.05 + 0.6 * u[2], 0.05 + 0.6 * u[3], 3.0 * u[4]));
      } else {
        physics::Obstacle disc;
        disc.shape = physics::ObstacleShape::circle;
        disc.center = c;
        disc.radius = 0.02 + 0.3 * u[2];
        obstacles.push_back(disc);
      }
    }
    const double clearance = 0.05 + 0.55 * uniform(k++, 0.0, 1.0), resolution = map % 3 == 0 ? 0.1 : 0.05;
    const PlanGrid grid(arena, obstacles, clearance, resolution);
    for (int query = 0; query < 80; ++query) {
      const Vec2 p{uniform(k++, -1.999, 1.999), uniform(k++, -1.499, 1.499)};
      const std::int64_t cell = cell_of(grid, arena, p);
      const std::int64_t expected = breadth_first_free(grid, cell);
      REQUIRE(grid.endpoint(p) == expected);
      if (expected < 0) continue;
      const std::int64_t dx = std::abs(expected % grid.columns() - cell % grid.columns());
      const std::int64_t dy = std::abs(expected / grid.columns() - cell / grid.columns());
      if (dx + dy >= 4) ++far;  // ties among several free cells of a ring are met on these
      const std::int64_t cx = cell % grid.columns(), cy = cell / grid.columns();
      if (std::min({cx, cy, grid.columns() - 1 - cx, grid.rows() - 1 - cy}) < dx + dy) ++by_edge;  // rings cut by the edge
    }
  }
  CHECK(far > 200);
  CHECK(by_edge > 100);
}

TEST_CASE("no free cell at all: the lookup says so, as the search did", "[navigation][planning]") {
  const physics::Arena arena{0.0, 0.0, 1.0, 0.6};
  const PlanGrid shut(arena, {}, 0.5, 0.05);  // every cell within 0.5 m of a wall
  REQUIRE(shut.cells() == 240);
  for (std::int64_t c = 0; c < shut.cells(); ++c) REQUIRE(shut.blocked_cell(c));
  CHECK(shut.endpoint({0.5, 0.3}) == -1);
  CHECK(breadth_first_free(shut, cell_of(shut, arena, {0.5, 0.3})) == -1);
}
