// LinkState, the rule between the two exchanges, and the factory.
#include "vipro/core/link_network.hpp"

#include <algorithm>
#include <stdexcept>

#include "exchange/window_dispatch.hpp"
#include "exchange/link_exchanges.hpp"

namespace vipro::core {

LinkState::LinkState(const Graph& g, const History& h)
    : dimensions(h.dimensions()), dynamic(g.topology() == Topology::disk), graph_(&g) {
  if (dynamic) rows_.assign_rows(g.offsets(), g.neighbours());  // no links until the radio reaches some
  const auto e = static_cast<std::size_t>(g.edge_count());
  receiver.resize(e);
  for (std::int32_t i = 0; i < g.agents(); ++i)
    for (auto k = g.offsets()[static_cast<std::size_t>(i)]; k < g.offsets()[static_cast<std::size_t>(i) + 1]; ++k)
      receiver[static_cast<std::size_t>(k)] = i;
  carried.assign(e, 1);
  last_heard.assign(e, 0);
  alive.assign(e, 1);
  held.resize(e * static_cast<std::size_t>(dimensions));
  held_own.resize(held.size());
  const double* x0 = h.initial();
  for (std::int32_t c = 0; c < dimensions; ++c)
    for (std::size_t k = 0; k < e; ++k) {
      held[c * e + k] = x0[c * h.stride() + g.neighbours()[k]];
      held_own[c * e + k] = x0[c * h.stride() + receiver[k]];
    }
  held_sent.assign(e, 0);
  age_sum.assign(e, 0);
  age_max.assign(e, 0);
  lost.assign(e, 0);
  down.assign(e, 0);
  unsent.assign(e, 0);
}

void LinkState::refresh_current(const History& h, std::int64_t k) {
  const std::size_t e_count = links();
  const std::int32_t* from = graph().neighbours().data();
  const double* row = h.row(k);
  for (std::size_t e = 0; e < e_count; ++e)
    if (held_sent[e] == k)
      for (std::int32_t c = 0; c < dimensions; ++c) {
        held[static_cast<std::size_t>(c) * e_count + e] = row[c * h.stride() + from[e]];
        if (!held_own.empty()) held_own[static_cast<std::size_t>(c) * e_count + e] = row[c * h.stride() + receiver[e]];
      }
}

std::pair<std::int32_t, std::int32_t> NetworkDef::delay_range(std::int32_t base_delay) const {
  std::pair<std::int32_t, std::int32_t> range{base_delay, base_delay};
  if (!link_delay.empty()) {
    const auto [lo, hi] = std::minmax_element(link_delay.begin(), link_delay.end());
    range = {*lo, *hi};
  }
  if (jitter != Jitter::none) range.second += jitter_max;
  return range;
}

std::string NetworkDef::delay_label(std::int32_t base_delay) const {
  std::string s;
  if (link_delay.empty()) {
    s = std::to_string(base_delay);
  } else {
    const auto [lo, hi] = std::minmax_element(link_delay.begin(), link_delay.end());
    s = *lo == *hi ? std::to_string(*lo) : std::to_string(*lo) + ".." + std::to_string(*hi);
  }
  if (jitter != Jitter::none) s += "+j" + std::to_string(jitter_max);
  return s;
}

ExchangeKind exchange_kind(const NetworkDef& net, std::int32_t base_delay) {
  std::int32_t longest = base_delay;
  for (std::int32_t d : net.link_delay) longest = std::max(longest, d);
  const bool gilbert = net.loss_model == LossModel::gilbert_elliott;
  const bool fits = net.schedule.empty() && net.link_timeout < 0 && !net.event_triggered && !net.loss_adjustable &&
                    (net.jitter == Jitter::none || net.jitter_max <= detail::window_jitter_max) &&
                    (!(gilbert || net.radio.on) || longest <= detail::window_chain_delay_max);
  return fits ? ExchangeKind::windowed : ExchangeKind::general;
}

std::unique_ptr<LinkExchange> make_exchange(ExchangeKind kind, const LinkModel& model) {
  if (model.graph.topology() == Topology::disk) return detail::make_disk_exchange(model);
  if (kind == ExchangeKind::general) return detail::make_general_exchange(model);
  if (exchange_kind(model.network, model.base_delay) != ExchangeKind::windowed)
    throw std::invalid_argument("network: the windowed exchange does not apply to this network");
  return detail::make_windowed_exchange(model);
}

}  // namespace vipro::core
