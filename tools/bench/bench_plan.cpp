// The planner's cost on the largest grid it builds (4 million cells: a 100 x 100 m arena at the
// default 0.05 m): one plan() whose start and goal lie in blocked cells by walls (each is first
// moved to its nearest free cell, as a robot parked by a wall is on every plan), and that lookup
// alone, for a point by a wall and one deep inside a 2 x 2 m box.
// Run: build/release/tools/bench/vipro_bench_plan
#include <benchmark/benchmark.h>

#include <vector>

#include "vipro/navigation/plan_grid.hpp"
#include "vipro/physics/obstacles.hpp"

using namespace vipro;
using navigation::PlanGrid;
using navigation::Vec2;

namespace {

physics::Obstacle wall(Vec2 a, Vec2 b) {
  physics::Obstacle o;
  o.shape = physics::ObstacleShape::polyline;
  o.points = {a, b};
  return o;
}

// a wall across most of the arena at x = 0 (the way goes round its end at y = 40) and a 2 m box
const PlanGrid& large_grid() {
  static const std::vector<physics::Obstacle> obstacles = {wall({0.0, -50.0}, {0.0, 40.0}),
                                                           physics::make_box({20.0, 0.0}, 2.0, 2.0, 0.0)};
  static const PlanGrid grid({-50.0, -50.0, 50.0, 50.0}, obstacles, 0.155, 0.05);
  return grid;
}

// both 0.13 m from the wall, inside its 0.155 m clearance: blocked cells
void BM_PlanBlockedEnds(benchmark::State& st) {
  const PlanGrid& grid = large_grid();
  for (auto _ : st) benchmark::DoNotOptimize(grid.plan({-0.13, -20.0}, {0.13, -20.0}).size());
}
BENCHMARK(BM_PlanBlockedEnds)->Unit(benchmark::kMillisecond);

// the nearest free cell: Arg 0 a point by the wall (a cell away), 1 the box's centre (about 23 cells)
void BM_EndpointBlocked(benchmark::State& st) {
  const PlanGrid& grid = large_grid();
  const Vec2 p = st.range(0) == 0 ? Vec2{0.13, -20.0} : Vec2{20.0, 0.0};
  for (auto _ : st) benchmark::DoNotOptimize(grid.endpoint(p));
}
BENCHMARK(BM_EndpointBlocked)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
