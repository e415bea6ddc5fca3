#pragma once
// Internal to distributed: the per-link network's part of metrics.json ("network") over the
// ranks. Each rank counts the messages of its own agents' links (its rows of the whole graph's
// CSR); rank 0 gathers the counters, and after the run makes the summary with sim's own function
// from the whole model it loads again, so the file is the single process's: integer counts summed
// (exact), the ages' double sum taken along the ranks in link order, as one process's loop adds
// them.

#include <cstdint>
#include <optional>
#include <vector>

#include "vipro/core/consensus.hpp"
#include "vipro/distributed/partition.hpp"
#include "vipro/distributed/run.hpp"
#include "vipro/metrics/metrics.hpp"

namespace vipro::distributed::detail {

// where each block's links lie in the whole graph's CSR, taken before the whole model is dropped
struct LinkLayout {
  bool active = false;     // a per-link network: there are counters to gather
  std::int64_t links = 0;  // of the whole graph
  std::int32_t own_links = 0;
  // index order: each block's links are one range of the whole CSR, per rank (when links <=
  // sim::listed_links_max); another order: the block's links' indices in it, run by run
  std::vector<int> counts, displs;
  bool reordered = false;
  std::vector<core::LinkKeyRun> runs;  // reordered: the block model's NetworkDef::link_keys
};
LinkLayout link_layout(const core::Consensus& whole, const core::Consensus& part, const HaloPlan& plan, int ranks,
                       bool reordered);

// every rank (collective): the counters on rank 0, nullopt on the others and without a network
std::optional<LinkCounts> gather_link_counts(const LinkLayout& layout, const core::ConsensusState& state,
                                             std::int64_t steps_run, double& mpi_seconds);

// rank 0, after the run: metrics.json's network part from the gathered counters and the whole graph
metrics::NetworkSummary network_summary(const LinkCounts& counts, const core::Graph& whole);

}  // namespace vipro::distributed::detail
