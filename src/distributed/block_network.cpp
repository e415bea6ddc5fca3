// A block's part of the per-link network, and when the halo must move (block_state.hpp, halo.hpp).
#include <algorithm>
#include <limits>
#include <type_traits>

#include "block_state.hpp"
#include "halo.hpp"
#include "vipro/distributed/run.hpp"

namespace vipro::distributed {

std::int32_t halo_batch(std::int32_t delay) { return delay < 1 ? 1 : delay < batch_limit ? delay : batch_limit; }

}  // namespace vipro::distributed

namespace vipro::distributed::detail {

core::NetworkDef block_network(const core::NetworkDef& whole, const core::Graph& graph, const Block& block) {
  if (!whole.active()) return whole;
  const auto first = graph.offsets()[static_cast<std::size_t>(block.begin)];
  const auto last = graph.offsets()[static_cast<std::size_t>(block.end)];
  core::NetworkDef part = whole;
  // a new vector for the block's own (the copy of the whole one is freed, not kept as capacity)
  auto own_links = [&](const auto& whole_links, auto& per_link) {
    if (!whole_links.empty()) per_link = std::decay_t<decltype(per_link)>(whole_links.begin() + first, whole_links.begin() + last);
  };
  own_links(whole.link_delay, part.link_delay);
  own_links(whole.link_loss, part.link_loss);
  part.link_key_base = static_cast<std::uint64_t>(first);
  return part;
}

namespace {

// the shortest delay of a link whose receiver and sender sit on different ranks (the whole run's
// history depth when no link crosses)
std::int32_t cross_delay_min(const core::Consensus& whole, int ranks) {
  const core::Graph& g = whole.graph();
  const std::vector<std::int32_t>& link_delay = whole.def().network.link_delay;
  const std::int32_t n = g.agents();
  std::int32_t shortest = std::numeric_limits<std::int32_t>::max();
  for (std::int32_t i = 0; i < n; ++i) {
    const int here = owner_of(i, n, ranks);
    const auto row = g.neighbours(i);
    const auto e0 = g.offsets()[static_cast<std::size_t>(i)];
    for (std::size_t k = 0; k < row.size(); ++k)
      if (owner_of(row[k], n, ranks) != here)
        shortest = std::min(shortest, link_delay.empty() ? whole.delay() : link_delay[static_cast<std::size_t>(e0) + k]);
  }
  return shortest == std::numeric_limits<std::int32_t>::max() ? whole.history_depth() : shortest;
}

}  // namespace

Cadence exchange_cadence(const core::Consensus& whole, int ranks) {
  if (!whole.def().network.active()) return {.lead = whole.delay(), .batch = halo_batch(whole.delay()), .same_step = false};
  // The link exchange of step t, which ends the step computing x(t), reads a cross link's sender
  // at row t - d_e >= t - d_x: as the uniform delay d_x - 1 would. With d_x = 0 the row is the
  // one just computed: it moves at once, and the links that delivered it are refreshed.
  const std::int32_t shortest = cross_delay_min(whole, ranks);
  return {.lead = shortest - 1, .batch = halo_batch(shortest), .same_step = shortest == 0};
}

}  // namespace vipro::distributed::detail
