// The moving disk swarm (issue 30): N agents, 2-D, uniform in a square at 3.2 agents/m², a radio
// of 1 m (about 10 neighbours), delay 2, constant gain, no physics. "Moving": the gain pulls each
// agent towards the neighbours it hears, so pairs come into and leave range every step; "static":
// gain 0, the same links every step. The scenes are generated here, not committed.
//
//   build/release/tools/bench/vipro_bench_run --benchmark_filter='Swarm|StartUp' --benchmark_repetitions=3
//
// BM_SwarmProcess times `vipro run` on the scene as a whole process (metrics.json and network.csv,
// as a user's run writes them; no states.csv); BM_SwarmPeer the plain C program of swarm_peer.c
// doing the same semantic work; BM_SwarmSteps runs 100 steps in this process and reports the
// first 20 steps' time against the last 20's (a step must not cost more as the run goes on);
// BM_StartUpProcess the ring of 10⁶ agents, d = 70, for one step.
// Each also reports cpu_s, the CPU seconds (user + system) of the process or of the steps: on a
// machine shared with other work the wall time measures the others too, the CPU time does not.
// "Static" has a gain of 1e-9: the states move by 1e-10 m, so the links stay the same.
#include <benchmark/benchmark.h>
#include <time.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "private_dir.hpp"
#include "run_process.hpp"
#include "vipro/scene/scene.hpp"
#include "vipro/sim/simulation.hpp"

extern "C" double swarm_peer_run(int n, int steps, int delay, double gain, double scale, double range, double low,
                                 double high, std::uint64_t seed);

using namespace vipro;

namespace {

constexpr double density = 3.2, range = 1.0, low = -5.0, high = 5.0, moving_gain = 0.002, static_gain = 1e-9;
constexpr int swarm_delay = 2;

// the square's side over the states' span: positions = scale · x
double swarm_scale(std::int64_t agents) { return std::sqrt(static_cast<double>(agents) / density) / (high - low); }

std::string swarm_scene(std::int64_t agents, std::int64_t steps, bool moving) {
  return "name = \"swarm\"\nseed = 7\nsteps = " + std::to_string(steps) + "\n[network]\nagents = " + std::to_string(agents) +
         "\ntopology = \"disk\"\ndimensions = 2\ndelay = " + std::to_string(swarm_delay) +
         "\n[network.radio]\nrange = 1.0\n[initial]\nlow = -5.0\nhigh = 5.0\n[gain]\nmode = \"constant\"\nvalue = " +
         (moving ? std::to_string(moving_gain) : std::string("1e-9")) +
         "\n[physics]\nenabled = false\n[robots]\nmapping = \"plane\"\nformation = \"none\"\nscale = " +
         std::to_string(swarm_scale(agents)) + "\n[render]\nenabled = false\n[output]\nstates = false\nrobots = false\n";
}

using bench::run_vipro;

constexpr std::int64_t process_steps = 40;

double thread_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

void BM_SwarmProcess(benchmark::State& st) {
  const std::int64_t agents = st.range(0);
  const bool moving = st.range(1) != 0;
  const bench::PrivateDir dir("vipro_bench_swarm");  // its own: two benchmark runs at once do not meet
  const auto scene = dir / "swarm.toml";
  std::ofstream(scene) << swarm_scene(agents, process_steps, moving);
  double cpu_s = 0.0;
  for (auto _ : st)
    if (!run_vipro({"run", "--quiet", "--no-render", scene.string(), "--out", (dir / "out").string()}, cpu_s)) {
      st.SkipWithError("vipro run failed");
      break;
    }
  st.counters["cpu_s"] = benchmark::Counter(cpu_s, benchmark::Counter::kAvgIterations);
  st.SetItemsProcessed(st.iterations() * agents * process_steps);  // agent-steps
  st.SetLabel(moving ? "moving" : "static");
}

void BM_SwarmPeer(benchmark::State& st) {
  const std::int64_t agents = st.range(0);
  const bool moving = st.range(1) != 0;
  double cpu_s = 0.0;
  for (auto _ : st) {
    const double t0 = thread_seconds();
    benchmark::DoNotOptimize(swarm_peer_run(static_cast<int>(agents), static_cast<int>(process_steps), swarm_delay,
                                            moving ? moving_gain : static_gain, swarm_scale(agents), range, low, high, 7));
    cpu_s += thread_seconds() - t0;
  }
  st.counters["cpu_s"] = benchmark::Counter(cpu_s, benchmark::Counter::kAvgIterations);
  st.SetItemsProcessed(st.iterations() * agents * process_steps);
  st.SetLabel(moving ? "moving" : "static");
}

// 100 steps in this process, each timed in CPU seconds: the first 20 against the last 20; and the
// links at step 0 and 100 (the swarm draws together: a step's work follows its links)
void BM_SwarmSteps(benchmark::State& st) {
  const std::int64_t agents = st.range(0), steps = 100;
  const scene::Model m = scene::load_string(swarm_scene(agents, steps, true), "swarm.toml");
  double first = 0.0, last = 0.0, links_first = 0.0, links_last = 0.0;
  for (auto _ : st) {
    sim::Stepper run(m);
    std::vector<double> seconds;
    links_first = static_cast<double>(run.state().links()->links());
    while (!run.finished()) {
      const double t0 = thread_seconds();
      run.advance();
      seconds.push_back(thread_seconds() - t0);
    }
    links_last = static_cast<double>(run.state().links()->links());
    first = last = 0.0;
    for (std::size_t k = 0; k < 20; ++k) first += seconds[k], last += seconds[seconds.size() - 1 - k];
    benchmark::DoNotOptimize(run.summary().final_disagreement);
  }
  st.counters["first20_ms"] = first * 1e3;
  st.counters["last20_ms"] = last * 1e3;
  st.counters["last_over_first"] = last / first;
  st.counters["links_0"] = links_first;
  st.counters["links_100"] = links_last;
}

// the ring of 10⁶, d = 70, one step: what starting a run costs
void BM_StartUpProcess(benchmark::State& st) {
  const bench::PrivateDir dir("vipro_bench_start_up");
  const auto out = dir / "out";
  double cpu_s = 0.0;
  for (auto _ : st)
    if (!run_vipro({"run", "--quiet", "--no-render", "--set", "network.agents=1000000", "--set", "network.delay=70", "--set",
                    "gain.mode=\"constant\"", "--set", "steps=1", "--set", "physics.enabled=false", "--set",
                    "output.states=false", "--set", "output.robots=false", "--out", out.string()},
                   cpu_s)) {
      st.SkipWithError("vipro run failed");
      break;
    }
  st.counters["cpu_s"] = benchmark::Counter(cpu_s, benchmark::Counter::kAvgIterations);
}

}  // namespace

BENCHMARK(BM_SwarmProcess)->ArgsProduct({{25000, 100000, 400000}, {1, 0}})->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
BENCHMARK(BM_SwarmPeer)->ArgsProduct({{25000, 100000, 400000}, {1, 0}})->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
BENCHMARK(BM_SwarmSteps)->Arg(100000)->Arg(400000)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
BENCHMARK(BM_StartUpProcess)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
