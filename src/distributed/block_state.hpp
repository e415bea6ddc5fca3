#pragma once
// Internal to distributed: one rank's part of the model, its block of agents and its halo, as a
// core::Consensus of its own over the local graph (partition.hpp). The update of an own agent reads
// the same values in the same order as in the single process, so it gives the same bits.

#include <cstdint>
#include <vector>

#include "vipro/core/consensus.hpp"
#include "band_law.hpp"
#include "vipro/distributed/partition.hpp"

namespace vipro::distributed::detail {

// The block's part of a per-link network (block_network.cpp): the whole network's, with the
// per-link delays and loss rates of the block's own links only (its own agents' rows of the whole
// graph's CSR, in local order: one range of it in index order, a range per row in another; the
// halo's rows are empty), and the draws keyed by the whole graph's link indices
// (NetworkDef::link_keys). Inactive stays inactive.
core::NetworkDef block_network(const core::NetworkDef& whole, const core::Graph& graph, const HaloPlan& plan);

// the local model: the whole model's law, delay, gain and dimensions over the block and its halo,
// which start from their x(0)
inline core::Consensus block_model(const core::Consensus& whole, const HaloPlan& plan, const core::Graph& local) {
  const core::ConsensusDef& def = whole.def();
  core::ConsensusDef part;
  part.graph = local;
  part.delay = def.delay;
  part.rule = def.rule;
  part.gain = def.gain;
  part.dimensions = def.dimensions;
  part.protocol = def.protocol;
  part.network = block_network(def.network, def.graph, plan);
  // a block of a ring or a path steps with the band kernel (band_law.hpp), the others with the engine's
  if (!def.law && !def.protocol.active() && def.protocol.order() == 1)
    part.law = band_law(def.rule, band_of(local, plan.block.size()));
  const auto d = static_cast<std::size_t>(def.dimensions);
  part.initial.reserve(static_cast<std::size_t>(plan.local_agents()) * d);
  auto add = [&](std::int32_t global) {
    for (std::size_t c = 0; c < d; ++c) part.initial.push_back(def.initial[static_cast<std::size_t>(global) * d + c]);
  };
  for (std::int32_t l = 0; l < plan.block.size(); ++l) add(plan.agent(l));
  for (std::int32_t j : plan.halo) add(j);
  return core::Consensus(std::move(part));
}

}  // namespace vipro::distributed::detail
