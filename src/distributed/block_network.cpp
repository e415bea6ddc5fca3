// A block's part of the per-link network, and when the halo must move (block_state.hpp, halo.hpp).
#include <algorithm>
#include <limits>
#include <type_traits>
#include <utility>
#include <vector>

#include "block_state.hpp"
#include "halo.hpp"
#include "vipro/distributed/run.hpp"

namespace vipro::distributed {

std::int32_t halo_batch(std::int32_t delay) { return delay < 1 ? 1 : delay < batch_limit ? delay : batch_limit; }

}  // namespace vipro::distributed

namespace vipro::distributed::detail {

core::NetworkDef block_network(const core::NetworkDef& whole, const core::Graph& graph, const HaloPlan& plan) {
  if (!whole.active()) return whole;
  core::NetworkDef part = whole;
  // the own rows' links, row after row in local order, each a range [first, last) of the whole
  // CSR; rows that follow each other in the whole CSR make one key run
  std::vector<std::pair<std::int64_t, std::int64_t>> rows;
  std::int64_t local_links = 0;
  part.link_keys.clear();
  for (std::int32_t l = 0; l < plan.block.size(); ++l) {
    const auto i = static_cast<std::size_t>(plan.agent(l));
    const std::int64_t first = graph.offsets()[i], last = graph.offsets()[i + 1];
    if (first == last) continue;
    if (rows.empty() || rows.back().second != first) {
      rows.emplace_back(first, last);
      part.link_keys.push_back({static_cast<std::uint64_t>(local_links), static_cast<std::uint64_t>(first)});
    } else {
      rows.back().second = last;
    }
    local_links += last - first;
  }
  // a new vector for the block's own (the copy of the whole one is freed, not kept as capacity)
  auto own_links = [&](const auto& whole_links, auto& per_link) {
    if (whole_links.empty()) return;
    std::decay_t<decltype(per_link)> mine;
    mine.reserve(static_cast<std::size_t>(local_links));
    for (const auto& [first, last] : rows) mine.insert(mine.end(), whole_links.begin() + first, whole_links.begin() + last);
    per_link = std::move(mine);
  };
  own_links(whole.link_delay, part.link_delay);
  own_links(whole.link_loss, part.link_loss);
  return part;
}

namespace {

// the shortest delay of a link whose receiver and sender sit on different ranks (the whole run's
// history depth when no link crosses)
std::int32_t cross_delay_min(const core::Consensus& whole, const AgentOrder& order, int ranks) {
  const core::Graph& g = whole.graph();
  const std::vector<std::int32_t>& link_delay = whole.def().network.link_delay;
  const std::int32_t n = g.agents();
  std::int32_t shortest = std::numeric_limits<std::int32_t>::max();
  for (std::int32_t i = 0; i < n; ++i) {
    const int here = order.owner(i, n, ranks);
    const auto row = g.neighbours(i);
    const auto e0 = g.offsets()[static_cast<std::size_t>(i)];
    for (std::size_t k = 0; k < row.size(); ++k)
      if (order.owner(row[k], n, ranks) != here)
        shortest = std::min(shortest, link_delay.empty() ? whole.delay() : link_delay[static_cast<std::size_t>(e0) + k]);
  }
  return shortest == std::numeric_limits<std::int32_t>::max() ? whole.history_depth() : shortest;
}

}  // namespace

Cadence exchange_cadence(const core::Consensus& whole, const AgentOrder& order, int ranks) {
  if (!whole.def().network.active()) return {.lead = whole.delay(), .batch = halo_batch(whole.delay()), .same_step = false};
  // The link exchange of step t, which ends the step computing x(t), reads a cross link's sender
  // at row t - d_e >= t - d_x: as the uniform delay d_x - 1 would. With d_x = 0 the row is the
  // one just computed: it moves at once, and the links that delivered it are refreshed.
  const std::int32_t shortest = cross_delay_min(whole, order, ranks);
  return {.lead = shortest - 1, .batch = halo_batch(shortest), .same_step = shortest == 0};
}

}  // namespace vipro::distributed::detail
