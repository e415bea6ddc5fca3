// The analysis' costs: ρ along a row of 25 gains on a 10-agent irregular graph (a stability map's
// row), by a dense eigen-decomposition per gain against the tracker's Aberth continuation; the
// modes' polynomials at a long delay. Run: build/release/tools/bench/vipro_bench_analysis
#include <benchmark/benchmark.h>

#include "vipro/analysis/spectrum.hpp"
#include "vipro/scene/scene.hpp"

using namespace vipro;

namespace {

scene::Model irregular(std::int64_t delay) {
  return scene::load_file(VIPRO_SOURCE_DIR "/scenes/examples/random-graph.toml",
                          {"network.agents=10", "network.delay=" + std::to_string(delay), "physics.enabled=false"});
}

constexpr int row = 25;
double gain(int i) { return 0.01 + 0.24 * i / (row - 1); }

void BM_MapRowDense(benchmark::State& st) {
  const scene::Model m = irregular(st.range(0));
  const analysis::LinearModel lm{&m.consensus.graph(), m.consensus.def().rule, m.consensus.delay(), {}};
  const auto s = analysis::laplacian_spectrum(m.consensus.graph());
  for (auto _ : st)
    for (int i = 0; i < row; ++i) benchmark::DoNotOptimize(analysis::spectral_radius(lm, s, gain(i)).rho);
}
BENCHMARK(BM_MapRowDense)->Arg(10)->Arg(40)->Arg(80)->Unit(benchmark::kMillisecond);

void BM_MapRowTracker(benchmark::State& st) {
  const scene::Model m = irregular(st.range(0));
  const analysis::LinearModel lm{&m.consensus.graph(), m.consensus.def().rule, m.consensus.delay(), {}};
  const auto s = analysis::laplacian_spectrum(m.consensus.graph());
  for (auto _ : st) {
    analysis::RadiusTracker tracker(lm, s);
    for (int i = 0; i < row; ++i) benchmark::DoNotOptimize(tracker.at(gain(i)).rho);
  }
}
BENCHMARK(BM_MapRowTracker)->Arg(10)->Arg(40)->Arg(80)->Unit(benchmark::kMillisecond);

// the ring of 6 at d = 500: three distinct modes' polynomials of degree 501
void BM_ModesRowDense(benchmark::State& st) {
  const core::Graph ring = core::Graph::ring(6);
  const auto s = analysis::laplacian_spectrum(ring);
  for (auto _ : st)
    for (int i = 0; i < row; ++i)
      benchmark::DoNotOptimize(analysis::radius_from_modes(s, core::UpdateRule::neighbor, gain(i) / 2, 500).rho);
}
BENCHMARK(BM_ModesRowDense)->Unit(benchmark::kMillisecond);

void BM_ModesRowTracker(benchmark::State& st) {
  const core::Graph ring = core::Graph::ring(6);
  const auto s = analysis::laplacian_spectrum(ring);
  const analysis::LinearModel lm{&ring, core::UpdateRule::neighbor, 500, {}};
  for (auto _ : st) {
    analysis::RadiusTracker tracker(lm, s);
    for (int i = 0; i < row; ++i) benchmark::DoNotOptimize(tracker.at(gain(i) / 2).rho);
  }
}
BENCHMARK(BM_ModesRowTracker)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
