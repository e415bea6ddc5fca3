#include "vipro/core/trigger_rules.hpp"

#include <utility>

namespace vipro::core {

std::optional<BrokenRule> broken_trigger_rule(const ConsensusDef& def) {
  const ProtocolDef& p = def.protocol;
  if (!p.event_triggered()) return std::nullopt;
  const std::pair<const char*, double> terms[] = {{"protocol.threshold", p.threshold},
                                                  {"protocol.threshold_decay_start", p.threshold_decay_start},
                                                  {"protocol.threshold_decay_rate", p.threshold_decay_rate}};
  for (const auto& [key, value] : terms)
    if (!(value >= 0.0)) return BrokenRule{key, std::string(key) + ": the event threshold's terms must be >= 0"};
  if (def.graph.topology() == Topology::disk)
    return BrokenRule{"protocol.trigger", "protocol.trigger = \"event\": not on topology = \"disk\" for now (a fixed "
                                          "topology with a radio works)"};
  // under the uniform delay the neighbours read x̂ from a history of their own, which local and
  // age gains (computed from x(k - d)) do not see; on a per-link network the links hold what was
  // broadcast, and every gain reads that
  if (!def.network.active() && def.gain.per_agent())
    return BrokenRule{"protocol.trigger", "protocol.trigger = \"event\": a local or age gain reads what each link "
                                          "holds, so it needs a per-link network (loss, jitter, per-link delays, a "
                                          "radio or link_timeout)"};
  if (p.own_broadcast() && def.network.active())
    return BrokenRule{"protocol.own_term", "protocol.own_term = \"broadcast\": under the uniform delay only, for now "
                                           "(this network is per link: loss, jitter, per-link delays, a radio or "
                                           "link_timeout)"};
  return std::nullopt;
}

}  // namespace vipro::core
