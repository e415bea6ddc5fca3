// One rank's step of a split run (docs/distributed.md): the block of a ring, rank 0 of 2, stepped
// with the band kernel a split run gives it (src/distributed/band_law.hpp) and with the generic
// CSR kernel it had before; beside it the single process's step of the whole ring. CPU time, so a
// loaded machine still compares them (items_per_second = agent-updates per second).
//
//   build/release/tools/bench/vipro_bench_split --benchmark_repetitions=5 --benchmark_report_aggregates_only
#include <benchmark/benchmark.h>

#include <cstdint>

#include "../../src/distributed/block_state.hpp"
#include "vipro/core/consensus.hpp"
#include "ring_def.hpp"
#include "vipro/distributed/partition.hpp"

using namespace vipro;

namespace {

constexpr int delay = 30;

core::Consensus ring(std::int32_t n) { return core::Consensus(bench::ring_def(n, delay)); }

void steps(benchmark::State& st, const core::Consensus& model, std::int64_t agents) {
  core::ConsensusState s(model);
  for (int k = 0; k < delay + 2; ++k) core::step(model, s);  // touch the whole history once
  for (auto _ : st) {
    core::step(model, s);
    benchmark::DoNotOptimize(s.disagreement());
  }
  st.SetItemsProcessed(st.iterations() * agents);
  st.counters["history_MiB"] = static_cast<double>(model.history_bytes()) / (1 << 20);
}

// arg 0: the generic CSR kernel (the block's model as before); 1: the band kernel
void BM_BlockStep(benchmark::State& st) {
  const auto n = static_cast<std::int32_t>(st.range(0));
  const core::Consensus whole = ring(n);
  const distributed::HaloPlan plan = distributed::plan_halo(whole.graph(), 0, 2);
  core::Consensus part = distributed::detail::block_model(whole, plan, distributed::local_graph(whole.graph(), plan));
  if (st.range(1) == 0) {
    core::ConsensusDef def = part.def();
    def.law = nullptr;
    part = core::Consensus(std::move(def));
  }
  steps(st, part, plan.block.size());
}

void BM_WholeStep(benchmark::State& st) {
  const auto n = static_cast<std::int32_t>(st.range(0));
  steps(st, ring(n), n);
}

}  // namespace

BENCHMARK(BM_BlockStep)->Args({3000000, 0})->Args({3000000, 1})->Args({1000, 0})->Args({1000, 1});
BENCHMARK(BM_WholeStep)->Arg(1500000)->Arg(500);
BENCHMARK_MAIN();
