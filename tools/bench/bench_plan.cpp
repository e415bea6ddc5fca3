// The planner's cost on the largest grid it builds (4 million cells: a 99.9 x 99.9 m arena at the
// default 0.05 m, 1998² cells, just within the limit): one plan() whose start and goal lie in
// blocked cells by walls (each is first moved to its nearest free cell, as a robot parked by a wall
// is on every plan), and that lookup alone, for a point by a wall and one deep inside a 2 x 2 m
// box; and a plan into a walled room in a 5000 m arena (cells over the obstacles only).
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
  static const std::vector<physics::Obstacle> obstacles = {wall({0.0, -49.95}, {0.0, 40.0}),
                                                           physics::make_box({20.0, 0.0}, 2.0, 2.0, 0.0)};
  static const PlanGrid grid({-49.95, -49.95, 49.95, 49.95}, obstacles, 0.155, 0.05);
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

// a 30 x 30 m room with a 1 m door in its east side, and a closed 2 x 2 m pen east of it
void BM_PlanLargeArena(benchmark::State& st) {
  auto polyline = [](std::vector<Vec2> points) {
    physics::Obstacle o;
    o.shape = physics::ObstacleShape::polyline;
    o.points = std::move(points);
    return o;
  };
  const std::vector<physics::Obstacle> obstacles = {
      polyline({{15.0, -0.5}, {15.0, -15.0}, {-15.0, -15.0}, {-15.0, 15.0}, {15.0, 15.0}, {15.0, 0.5}}),
      polyline({{39.0, -1.0}, {41.0, -1.0}, {41.0, 1.0}, {39.0, 1.0}, {39.0, -1.0}})};
  const PlanGrid grid({-2500.0, -2500.0, 2500.0, 2500.0}, obstacles, 0.155, 0.05);
  for (auto _ : st) benchmark::DoNotOptimize(grid.plan({-60.0, 0.0}, {0.0, 0.0}).size());
}
BENCHMARK(BM_PlanLargeArena)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
