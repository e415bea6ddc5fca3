// Core step throughput (agent-updates per second) and whole paper runs.
//
//   build/release/tools/bench/vipro_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only
//
// BM_PlainKernel is the yardstick the core issue names: the same arithmetic as a plain loop, then a
// second pass for the spread of the new row. BM_Step is vipro's step, which fuses the spread into
// the update. Both report items_per_second = agent-updates per second.
#include <benchmark/benchmark.h>

#pragma GCC diagnostic ignored "-Wpsabi"

#include <algorithm>
#include <cmath>
#include <atomic>
#include <string>
#include <thread>
#include <filesystem>
#include <vector>

#include "private_dir.hpp"
#include "vipro/analysis/spectrum.hpp"
#include "../../src/core/exchange/window_dispatch.hpp"
#include "vipro/core/connectivity.hpp"
#include "vipro/core/consensus.hpp"
#include "ring_def.hpp"
#include "vipro/core/rng.hpp"
#include "vipro/io/writers.hpp"
#include "vipro/sim/simulation.hpp"

using namespace vipro;

namespace {

constexpr int delay = 70;

core::ConsensusDef ring_def(std::int32_t n) { return bench::ring_def(n, delay); }

void BM_Step(benchmark::State& st) {
  const auto n = static_cast<std::int32_t>(st.range(0));
  const core::Consensus model(ring_def(n));
  core::ConsensusState s(model);
  for (int k = 0; k < delay + 2; ++k) core::step(model, s);  // touch the whole history once
  for (auto _ : st) {
    core::step(model, s);
    benchmark::DoNotOptimize(s.disagreement());
  }
  st.SetItemsProcessed(st.iterations() * n);
}

// The second-order law on the same ring (protocol.law = "second-order", T = 0.5, γ = 10, a constant
// 0.0005): the target is at least half BM_Step's agent-updates per second at 10^6 agents
// and d = 70. At that delay the ring is unstable for every gain tried, growing by 1.0027 a step
// at this one: it stays finite for the few thousand steps measured (checked at the end).
void BM_SecondOrderStep(benchmark::State& st) {
  const auto n = static_cast<std::int32_t>(st.range(0));
  core::ConsensusDef def = ring_def(n);
  def.gain.mode = core::GainMode::constant;
  def.gain.value = 0.0005;
  def.protocol.law = core::Law::second_order;
  def.protocol.dt = 0.5;
  def.protocol.damping = 10.0;
  const core::Consensus model(std::move(def));
  core::ConsensusState s(model);
  for (int k = 0; k < delay + 2; ++k) core::step(model, s);
  for (auto _ : st) {
    core::step(model, s);
    benchmark::DoNotOptimize(s.disagreement());
  }
  if (!s.finite()) st.SkipWithError("the state diverged: the steps measured did nothing");
  st.SetItemsProcessed(st.iterations() * n);
}

// The yardstick: x_new = x + a((l - x) + (r - x)) over a history of d + 2 rows, then the spread of
// the new row in a second pass, then the adaptive gain. Compiled twice: for the portable x86-64
// baseline and for AVX2 (what `-O3 -march=native` gives a plain C loop on these machines).
template <int Isa>
[[gnu::always_inline]] inline void plain_kernel(benchmark::State& st) {
  const auto n = static_cast<std::size_t>(st.range(0));
  const std::size_t slots = delay + 2;
  std::vector<double> hist(slots * n);
  core::NumpyRandom rng(302);
  rng.uniform(-5.0, 5.0, hist);
  double a = 0.12, d0 = 10.0;
  std::size_t k = delay + 1;
  for (auto _ : st) {
    const double* cur = &hist[(k % slots) * n];
    const double* del = &hist[((k - delay) % slots) * n];
    double* out = &hist[((k + 1) % slots) * n];
    out[0] = cur[0] + a * ((del[n - 1] - cur[0]) + (del[1] - cur[0]));
    for (std::size_t i = 1; i + 1 < n; ++i)
      out[i] = cur[i] + a * ((del[i - 1] - cur[i]) + (del[i + 1] - cur[i]));
    out[n - 1] = cur[n - 1] + a * ((del[n - 2] - cur[n - 1]) + (del[0] - cur[n - 1]));
    double lo = out[0], hi = out[0];
    for (std::size_t i = 1; i < n; ++i) {
      lo = out[i] < lo ? out[i] : lo;
      hi = out[i] > hi ? out[i] : hi;
    }
    a = 0.02 + 0.1 * std::min(1.0, (hi - lo) / d0);
    benchmark::DoNotOptimize(a);
    ++k;
  }
  st.SetItemsProcessed(st.iterations() * static_cast<std::int64_t>(n));
}

void BM_PlainKernel(benchmark::State& st) { plain_kernel<0>(st); }
[[gnu::target("avx2")]] void BM_PlainKernelAvx2(benchmark::State& st) { plain_kernel<1>(st); }

// One paper scene end to end, without output files and with states.csv.
void BM_PaperRun(benchmark::State& st) {
  const scene::Model m = scene::load_default({"physics.enabled=false", "render.enabled=false"});
  for (auto _ : st) benchmark::DoNotOptimize(sim::run(m).convergence_step);
  st.SetItemsProcessed(st.iterations() * m.steps * m.consensus.agents());
}

void BM_PaperRunWithStatesCsv(benchmark::State& st) {
  const scene::Model m = scene::load_default({"physics.enabled=false", "render.enabled=false"});
  const bench::PrivateDir dir("vipro_bench");  // its own: two benchmark runs at once do not meet
  for (auto _ : st) {
    io::StatesWriter w(dir / "states.csv", m);
    sim::StepObserver* obs[] = {&w};
    benchmark::DoNotOptimize(sim::run(m, obs).convergence_step);
  }
}

// The paper's eight runs over 1000 seeds (8000 runs of 2000 steps, no robots, no frames) on two
// threads, as vipro sweep runs them: each scene parsed once, reseeded per seed.
void BM_PaperSweep8000(benchmark::State& st) {
  std::vector<scene::Model> scenes;
  for (const char* mode : {"constant", "adaptive"})
    for (int d : {0, 10, 20, 50, 70}) {
      if (std::string(mode) == "adaptive" && d < 20) continue;
      scenes.push_back(scene::load_default({std::string("gain.mode=") + mode, "network.delay=" + std::to_string(d),
                                            "physics.enabled=false", "render.enabled=false"}));
    }
  for (auto _ : st) {
    std::atomic<int> next{0};
    std::atomic<std::int64_t> hits{0};
    auto worker = [&] {
      for (int i; (i = next.fetch_add(1)) < 8000;) {
        const auto m = scene::reseed(scenes[static_cast<std::size_t>(i / 1000)], static_cast<std::uint32_t>(i % 1000));
        if (sim::run(*m).convergence_step) ++hits;
      }
    };
    std::thread a(worker), b(worker);
    a.join();
    b.join();
    benchmark::DoNotOptimize(hits.load());
  }
  st.SetItemsProcessed(st.iterations() * 8000);
}

// vipro analyze's parts for the ring of 6 at d = 70: the spectrum and ρ by modes, the dense lifted
// matrix (420 x 420), and the best-constant-gain search
void BM_AnalyzeRadius(benchmark::State& st) {
  const core::Graph ring = core::Graph::ring(6);
  for (auto _ : st) {
    const auto s = analysis::laplacian_spectrum(ring);
    benchmark::DoNotOptimize(analysis::radius_from_modes(s, core::UpdateRule::neighbor, 0.12, 70).rho);
  }
}
void BM_AnalyzeLifted(benchmark::State& st) {
  const core::Graph ring = core::Graph::ring(6);
  for (auto _ : st) benchmark::DoNotOptimize(analysis::radius_lifted(ring, core::UpdateRule::neighbor, 0.12, 70).rho);
}
void BM_AnalyzeBestGain(benchmark::State& st) {
  const core::Graph ring = core::Graph::ring(6);
  const auto s = analysis::laplacian_spectrum(ring);
  for (auto _ : st) benchmark::DoNotOptimize(analysis::best_constant_gain(ring, s, core::UpdateRule::neighbor, 70, 0.5).gain);
}

// Per-link network on a ring: Bernoulli loss 5 %, uniform jitter up to 5 steps on a base delay of
// 20 (target at 10^5 agents: 100 M agent-updates/s). Args: delivery (0 latest, 1 fifo), agents,
// variant (0: the base delay for every link; 1: delays drawn per link from 15 .. 25; 2: Gilbert–
// Elliott loss at the same 5 % and geometric jitter).
void BM_NetworkLossJitter(benchmark::State& st) {
  const std::int32_t n = static_cast<std::int32_t>(st.range(1));
  core::ConsensusDef def = ring_def(n);
  def.delay = 20;
  if (st.range(2) == 1)
    for (std::int32_t e = 0; e < 2 * n; ++e)
      def.network.link_delay.push_back(15 + static_cast<std::int32_t>(core::counter_bits(7, e, 0, core::Stream{0}) % 11));
  def.network.jitter = core::Jitter::uniform;
  def.network.jitter_max = 5;
  def.network.loss_model = core::LossModel::bernoulli;
  def.network.loss = 0.05;
  if (st.range(2) == 2) {  // stationary loss 0.05: P(bad) = 0.01 / (0.01 + 0.09) = 0.1, half lost there
    def.network.jitter = core::Jitter::geometric;
    def.network.loss_model = core::LossModel::gilbert_elliott;
    def.network.ge_good_to_bad = 0.01;
    def.network.ge_bad_to_good = 0.09;
    def.network.ge_loss_good = 0.0;
    def.network.ge_loss_bad = 0.5;
  }
  def.network.delivery = st.range(0) == 0 ? core::Delivery::latest : core::Delivery::fifo;
  const core::Consensus model(def);
  core::ConsensusState s(model);
  for (int k = 0; k < 30; ++k) core::step(model, s);
  for (auto _ : st) {
    core::step(model, s);
    benchmark::DoNotOptimize(s.disagreement());
  }
  st.SetItemsProcessed(st.iterations() * n);
}

// The exchange alone (no consensus update) at each instruction set, on the ring of 10^5 above:
// Arg 0 is the portable loop, 1 AVX2 (what a processor without AVX-512 runs), 2 AVX-512.
void BM_WindowExchange(benchmark::State& st) {
  const auto isa = static_cast<core::detail::Isa>(st.range(0));
  if (!core::detail::isa_supported(isa)) return st.SkipWithError("not supported on this processor");
  constexpr std::int32_t n = 100000, base = 20, jitter_max = 5;
  const core::Graph ring = core::Graph::ring(n);
  const auto links = static_cast<std::size_t>(ring.edge_count());
  std::vector<std::int32_t> to;
  for (std::int32_t i = 0; i < n; ++i) to.insert(to.end(), 2, i);
  const std::int64_t window = base + jitter_max + 1;
  std::vector<double> history(static_cast<std::size_t>(window * n), 1.0);
  std::vector<std::uint64_t> queue(links, 0);
  std::vector<std::int64_t> held_sent(links, 0), age_sum(links, 0), age_max(links, 0), lost(links, 0);
  std::vector<double> held(links, 0.0);
  core::detail::WindowStep p;
  p.base = base;
  p.lossy = true;
  p.loss_threshold = 0.05 * 67108864.0;
  p.jitter_span = jitter_max + 1;
  p.history = history.data();
  p.row_size = n;
  p.window = window;
  p.stride = n;
  p.links = links;
  p.from = ring.neighbours().data();
  p.to = to.data();
  const core::detail::WindowLinks l{queue.data(),   held_sent.data(), held.data(), nullptr,
                                    age_sum.data(), age_max.data(),   lost.data(), nullptr};
  std::int64_t k = 0;
  for (; k < 30; ++k) p.k = k, core::detail::window_exchange(isa, p, l);
  for (auto _ : st) {
    p.k = k++;
    benchmark::DoNotOptimize(core::detail::window_exchange(isa, p, l));
  }
  st.SetItemsProcessed(st.iterations() * n);
}

}  // namespace

// The radio's cost per step: a 2-D lattice of agents standing where their states put them (no
// robots), 1 % Bernoulli loss on every link. Arg 1 says what decides the links:
//   0  the grid's links, no radio (the windowed exchange);
//   1  the grid's links, and a radio of 3 m range (neighbours 1.5 m apart: all carried) that
//      decides every link's message from the positions (the windowed exchange, which keeps each
//      link's last 64 verdicts);
//   2  no fixed links (topology "disk"): a radio of 2 m range finds the pairs in reach each step,
//      which on this lattice are the grid's links (diagonals are 2.12 m apart), and drops a pair
//      silent for H + 1 steps (the disk's default link_timeout);
//   3  the grid's links with silent neighbours dropped (link_timeout, as a disk has; the general
//      exchange and the masked kernel), no radio.
// The ratios to 0 and 3 are what the radio adds on the same links; the sizes show how it grows.
void BM_RadioStep(benchmark::State& st) {
  const auto side = st.range(0), what = st.range(1);
  const std::string agents = what == 2 ? "topology = \"disk\"\nagents = " + std::to_string(side * side)
                                       : "topology = \"grid\"\nrows = " + std::to_string(side) + "\ncols = " + std::to_string(side);
  std::string text = "steps = 100\n[network]\n" + agents + "\ndimensions = 2\ndelay = 3\nloss = 0.01\n" +
                     (what == 3 ? "link_timeout = 4\n" : "") +
                     "[physics]\nenabled = false\n[robots]\nmapping = \"plane\"\nformation = \"grid\"\n"
                     "formation_spacing = 1.5\nscale = 0.01\n[render]\nenabled = false\n";
  if (what == 1) text += "[network.radio]\nrange = 3.0\n";
  if (what == 2) text += "[network.radio]\nrange = 2.0\n";
  const scene::Model m = scene::load_string(text, "radio-bench.toml");
  for (auto _ : st) benchmark::DoNotOptimize(sim::run(m).final_disagreement);
  st.SetItemsProcessed(st.iterations() * 100 * side * side);  // agent-steps
  static const char* const labels[] = {"grid, no radio", "grid, radio", "disk, radio", "grid, link_timeout"};
  st.SetLabel(labels[what]);
}

// What λ₂ costs and how well it is resolved: one measurement of a side x side lattice (every link
// working; its λ₂ = 2 - 2 cos(π / side) is crowded by λ₃ = 4 sin²(π / side)... the hard case for
// Lanczos), against the exact value. nan: not resolved within the budget, so a run reports none.
void BM_Lambda2(benchmark::State& st) {
  const auto side = static_cast<std::int32_t>(st.range(0));
  const core::Graph g = core::Graph::grid(side, side);
  const std::vector<std::uint8_t> works(static_cast<std::size_t>(g.edge_count()), 1);
  core::ConnectivityMeter meter(g);
  core::Connectivity c;
  for (auto _ : st) c = meter.measure(works, true);
  const double exact = 2.0 - 2.0 * std::cos(3.141592653589793 / side);
  st.counters["lambda2_relative_error"] = (c.lambda2 - exact) / exact;  // nan: not resolved, so not reported
  st.counters["lanczos_steps"] = c.lanczos_steps;
  st.SetLabel(std::to_string(side * side) + " agents");
}

// What a run's repeated λ₂ costs: one measurement each of 16 working graphs of a random geometric
// graph (2000 agents, about 20 neighbours each; 2 % of the links down, different ones each time,
// as loss or a moving swarm changes them), by one meter that starts each Lanczos from the last
// Ritz vector (arg 1) or by a fresh meter each time (arg 0, a cold start)
void BM_Lambda2Changing(benchmark::State& st) {
  const bool warm = st.range(0) == 1;
  constexpr std::int32_t n = 2000;
  std::uint64_t state = 11;
  auto draw = [&] {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) / 9007199254740992.0;
  };
  std::vector<double> x(n), y(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = 20.0 * draw(), y[i] = 20.0 * draw();
  std::vector<core::Edge> edges;
  for (std::int32_t i = 0; i < n; ++i)
    for (std::int32_t j = i + 1; j < n; ++j)
      if (std::hypot(x[static_cast<std::size_t>(i)] - x[static_cast<std::size_t>(j)], y[static_cast<std::size_t>(i)] - y[static_cast<std::size_t>(j)]) < 1.3)
        edges.push_back({i, j, 1.0});
  const core::Graph g = core::Graph::from_edges(n, edges, false, core::Topology::custom);
  std::vector<std::vector<std::uint8_t>> rounds(16, std::vector<std::uint8_t>(static_cast<std::size_t>(g.edge_count())));
  for (auto& works : rounds)
    for (auto& w : works) w = draw() < 0.98 ? 1 : 0;
  std::int64_t steps = 0, measured = 0, unresolved = 0;
  for (auto _ : st) {
    core::ConnectivityMeter meter(g);
    for (const auto& works : rounds) {
      const core::Connectivity c = warm ? meter.measure(works, true) : core::ConnectivityMeter(g).measure(works, true);
      steps += c.lanczos_steps, ++measured, unresolved += c.lambda2_unresolved ? 1 : 0;
    }
  }
  st.counters["lanczos_steps"] = static_cast<double>(steps) / static_cast<double>(measured);
  st.counters["unresolved"] = static_cast<double>(unresolved) / static_cast<double>(measured);
  st.SetLabel(warm ? "warm" : "cold");
}

BENCHMARK(BM_Lambda2)->Arg(20)->Arg(70)->Arg(316)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Lambda2Changing)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RadioStep)->ArgsProduct({{158, 316, 632}, {0, 1, 2, 3}})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_NetworkLossJitter)->ArgsProduct({{0, 1}, {1000, 100000}, {0}})->Args({0, 100000, 1})->Args({0, 100000, 2})->UseRealTime();
BENCHMARK(BM_WindowExchange)->Arg(0)->Arg(1)->Arg(2)->UseRealTime();
BENCHMARK(BM_AnalyzeRadius)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AnalyzeLifted)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AnalyzeBestGain)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PaperSweep8000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Step)->Arg(6)->Arg(1000)->Arg(1000000)->UseRealTime();
BENCHMARK(BM_SecondOrderStep)->Arg(1000000)->UseRealTime();
BENCHMARK(BM_PlainKernel)->Arg(6)->Arg(1000)->Arg(1000000)->UseRealTime();
BENCHMARK(BM_PlainKernelAvx2)->Arg(6)->Arg(1000)->Arg(1000000)->UseRealTime();
BENCHMARK(BM_PaperRun)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PaperRunWithStatesCsv)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
