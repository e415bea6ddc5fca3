// `vipro analyze --ranks R` of a fixed graph: how `mpirun -np R vipro run` cuts it into blocks
// (network.partition, docs/distributed.md), from the split run's own partition code: the order's
// bandwidth, each rank's halo and what one halo exchange carries.
#include "analyze_report.hpp"
#include "vipro/core/graph_order.hpp"
#include "vipro/distributed/partition.hpp"

namespace vipro::app {

PartitionReport partition_report(const scene::Model& m, int ranks) {
  const core::Graph& g = m.consensus.graph();
  // the split run's own choice: RCM only where it is narrower than index order (choose_order)
  const distributed::ChosenOrder chosen = distributed::choose_order(g, m.partition == scene::Partition::rcm, ranks);
  const distributed::AgentOrder& order = chosen.order;
  PartitionReport p;
  p.order = chosen.partition;
  p.bandwidth = chosen.bandwidth;
  for (int r = 0; r < ranks; ++r) {
    const distributed::HaloPlan plan = distributed::plan_halo(g, r, ranks, order);
    p.halo_agents.push_back(static_cast<std::int64_t>(plan.halo.size()));
    for (const distributed::Peer& peer : plan.peers) {
      p.messages += peer.send.empty() ? 0 : 1;
      p.values_per_row += static_cast<std::int64_t>(peer.send.size());
    }
  }
  return p;
}

}  // namespace vipro::app
