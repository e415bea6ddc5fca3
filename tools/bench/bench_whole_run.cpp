// Whole runs, start-up included: the architecture issue's target is that `vipro run` with 10^6
// agents, d = 70, constant gain, 1000 steps, metrics only and physics off takes less time as a
// whole process than a plain -O3 loop over the same (d + 1)-row history takes for the same steps.
//
//   build/release/tools/bench/vipro_bench_run --benchmark_repetitions=5 --benchmark_report_aggregates_only
//
// BM_WholeRunProcess starts the vipro binary (fork and exec, wait) and times it as a whole;
// BM_PlainLoopRun allocates the history, draws x(0) and runs the plain loop, all inside the timing;
// BM_PaperSweepProcess times `vipro sweep` of 10 000 paper runs as a process. The process cases
// report cpu_s too (user + system of the process, run_process.hpp).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "private_dir.hpp"
#include "run_process.hpp"
#include "vipro/core/rng.hpp"

namespace {

using vipro::bench::PrivateDir;
using vipro::bench::run_vipro;

constexpr std::size_t agents = 1'000'000, delay = 70, steps = 1000;

void BM_WholeRunProcess(benchmark::State& st) {
  const PrivateDir dir("vipro_bench_whole_run");  // its own: two benchmark runs at once do not meet
  const std::string out = (dir / "out").string();
  double cpu_s = 0.0;
  for (auto _ : st)
    if (!run_vipro({"run", "--quiet", "--no-render", "--set", "network.agents=" + std::to_string(agents), "--set",
                    "network.delay=" + std::to_string(delay), "--set", "gain.mode=\"constant\"", "--set",
                    "steps=" + std::to_string(steps), "--set", "physics.enabled=false", "--set", "output.states=false",
                    "--set", "output.robots=false", "--out", out},
                   cpu_s)) {
      st.SkipWithError("vipro run failed");
      break;
    }
  st.counters["cpu_s"] = benchmark::Counter(cpu_s, benchmark::Counter::kAvgIterations);
  st.SetItemsProcessed(st.iterations() * static_cast<std::int64_t>(agents * steps));
}

// The paper sweep as a user runs it: `vipro sweep` of the d = 50 scene over 10 000 seeds (10 000
// runs of 2000 steps on every core), the CSV and its summary written; start-up included.
void BM_PaperSweepProcess(benchmark::State& st) {
  const PrivateDir top("vipro_bench_paper_sweep");
  const auto dir = top / "sweep";
  double cpu_s = 0.0;
  for (auto _ : st) {
    std::filesystem::remove_all(dir);  // each iteration a fresh sweep, not a finished one
    if (!run_vipro({"sweep", VIPRO_SOURCE_DIR "/scenes/paper/04-constant-d50.toml", "--vary", "seed=0:9999", "--out",
                    (dir / "sweep.csv").string()},
                   cpu_s)) {
      st.SkipWithError("vipro sweep failed");
      break;
    }
  }
  st.counters["cpu_s"] = benchmark::Counter(cpu_s, benchmark::Counter::kAvgIterations);
  st.SetItemsProcessed(st.iterations() * 10000);  // runs
}

// The yardstick: what a plain program does. x(0) kept apart, d + 1 rows, the neighbour update
// with a constant gain, then the spread of the new row in a second pass.
void BM_PlainLoopRun(benchmark::State& st) {
  for (auto _ : st) {
    const std::size_t n = agents, slots = delay + 1;
    std::unique_ptr<double[]> x0(new double[n]);
    std::unique_ptr<double[]> hist(new double[slots * n]);
    vipro::core::NumpyRandom rng(302);
    for (std::size_t i = 0; i < n; ++i) x0[i] = rng.uniform(-5.0, 5.0);
    std::copy(x0.get(), x0.get() + n, hist.get());
    const double a = 0.12;
    double spread = 0.0;
    for (std::size_t k = 0; k < steps; ++k) {
      const double* cur = &hist[(k % slots) * n];
      const double* del = k < delay ? x0.get() : &hist[((k - delay) % slots) * n];
      double* out = &hist[((k + 1) % slots) * n];
      // k >= delay: out is the row of x(k - d) itself, so the two ends are computed first
      const double first = cur[0] + a * ((del[n - 1] - cur[0]) + (del[1] - cur[0]));
      const double last = cur[n - 1] + a * ((del[n - 2] - cur[n - 1]) + (del[0] - cur[n - 1]));
      double left = del[0];
      for (std::size_t i = 1; i + 1 < n; ++i) {
        const double self = del[i];
        out[i] = cur[i] + a * ((left - cur[i]) + (del[i + 1] - cur[i]));
        left = self;
      }
      out[0] = first;
      out[n - 1] = last;
      double lo = out[0], hi = out[0];
      for (std::size_t i = 1; i < n; ++i) {
        lo = out[i] < lo ? out[i] : lo;
        hi = out[i] > hi ? out[i] : hi;
      }
      spread = hi - lo;
    }
    benchmark::DoNotOptimize(spread);
  }
  st.SetItemsProcessed(st.iterations() * static_cast<std::int64_t>(agents * steps));
}

}  // namespace

BENCHMARK(BM_WholeRunProcess)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
BENCHMARK(BM_PlainLoopRun)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
BENCHMARK(BM_PaperSweepProcess)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
BENCHMARK_MAIN();
