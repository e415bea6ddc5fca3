// Co-simulation cost. BM_BareBox2D steps a Box2D world built like physics::World (the same chassis
// bodies on their lanes and arena walls) whose bodies shuttle at 0.3 m/s, reversed every 200
// periods, with nothing else; BM_World advances physics::World, whose robots shuttle between
// targets 4 m apart, which adds the controller, the wheel servos and the no-slip impulse. Both time
// one consensus period (4 Box2D steps) with every body moving and no contacts; their ratio is the
// co-simulation overhead.
//
//   build/release/tools/bench/vipro_bench_physics --benchmark_repetitions=5 --benchmark_report_aggregates_only
#include <benchmark/benchmark.h>
#include <box2d/box2d.h>

#include <cmath>
#include <vector>

#include "vipro/physics/world.hpp"
#include "vipro/sim/simulation.hpp"

using namespace vipro;

namespace {

std::vector<physics::Pose> lanes(int n) {
  std::vector<physics::Pose> p;
  for (int i = 0; i < n; ++i) p.push_back({0.0, 0.4 * i, 0.0});
  return p;
}

void BM_BareBox2D(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  const physics::PhysicsDef phys;
  const physics::RobotsDef def;
  b2World world(b2Vec2(0.0f, 0.0f));
  world.SetAllowSleeping(false);
  b2BodyDef wall_def;
  b2Body* walls = world.CreateBody(&wall_def);
  const float w = 50.0f, h = 0.4f * static_cast<float>(n) + 1.0f;
  const b2Vec2 c[4] = {{-w, -1.0f}, {w, -1.0f}, {w, h}, {-w, h}};
  for (int k = 0; k < 4; ++k) {
    b2EdgeShape e;
    e.SetTwoSided(c[k], c[(k + 1) % 4]);
    walls->CreateFixture(&e, 0.0f);
  }
  b2PolygonShape box;
  box.SetAsBox(static_cast<float>(def.length / 2), static_cast<float>(def.width / 2));
  std::vector<b2Body*> bodies;
  for (const physics::Pose& p : lanes(n)) {
    b2BodyDef bd;
    bd.type = b2_dynamicBody;
    bd.position.Set(static_cast<float>(p.x), static_cast<float>(p.y));
    bd.allowSleep = false;
    bd.linearVelocity.Set(0.3f, 0.0f);
    b2Body* b = world.CreateBody(&bd);
    b->CreateFixture(&box, static_cast<float>(def.mass / (def.length * def.width)));
    bodies.push_back(b);
  }
  const float dt = static_cast<float>(phys.period / phys.substeps);
  std::int64_t period = 0;
  for (auto _ : st) {
    if (++period % 200 == 0)
      for (b2Body* b : bodies) b->SetLinearVelocity(-b->GetLinearVelocity());
    for (int s = 0; s < phys.substeps; ++s) world.Step(dt, phys.velocity_iterations, phys.position_iterations);
  }
  st.SetItemsProcessed(st.iterations());
}

void BM_World(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  const physics::PhysicsDef phys;
  const physics::RobotsDef def;
  const auto start = lanes(n);
  std::vector<physics::Vec2> pts;
  for (const auto& p : start) pts.push_back({p.x - 49.0, p.y}), pts.push_back({p.x + 49.0, p.y});
  physics::World world(phys, def, start, physics::fit_arena(phys, def, pts), std::make_unique<physics::DirectController>(def));
  std::int64_t period = 0;
  for (auto _ : st) {
    if (period++ % 200 == 0) {  // shuttle between x = +2 and x = -2
      const double x = (period / 200) % 2 == 0 ? 2.0 : -2.0;
      for (int i = 0; i < n; ++i) world.set_target(i, {x, start[static_cast<std::size_t>(i)].y});
    }
    world.advance();
  }
  st.SetItemsProcessed(st.iterations());
}

void BM_PaperRunWithRobots(benchmark::State& st) {
  const scene::Model m = scene::load_default();
  for (auto _ : st) benchmark::DoNotOptimize(sim::run(m).physics->convergence_step);
}

// the 1000-robot example's world: robot time per wall time is the real-time factor. Arg 0: the
// "direct" go-to law, arg 1: "navigate" (the plane's default: paths, ORCA through the neighbour grid)
void BM_Swarm1000Period(benchmark::State& st) {
  const char* controller = st.range(0) == 0 ? "robots.controller=direct" : "robots.controller=navigate";
  const scene::Model shortened =
      scene::load_file(VIPRO_SOURCE_DIR "/scenes/examples/swarm-1000.toml", {"steps=100", controller});
  for (auto _ : st) benchmark::DoNotOptimize(sim::run(shortened).physics->tracking_max);
  st.SetLabel(st.range(0) == 0 ? "direct" : "navigate");
  st.counters["real_time_factor"] = benchmark::Counter(
      100.0 * shortened.physics.period * static_cast<double>(st.iterations()), benchmark::Counter::kIsRate);
}

// the doorway example: eight robots planning round a wall and queueing at its door
void BM_DoorwayRun(benchmark::State& st) {
  const scene::Model m = scene::load_file(VIPRO_SOURCE_DIR "/scenes/navigation/doorway.toml",
                                          {"output.states=false", "output.robots=false"});
  for (auto _ : st) benchmark::DoNotOptimize(sim::run(m).physics->tracking_max);
  st.counters["real_time_factor"] = benchmark::Counter(
      static_cast<double>(m.steps) * m.physics.period * static_cast<double>(st.iterations()), benchmark::Counter::kIsRate);
}

}  // namespace

BENCHMARK(BM_BareBox2D)->Arg(6)->Arg(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_World)->Arg(6)->Arg(1000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PaperRunWithRobots)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Swarm1000Period)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DoorwayRun)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
