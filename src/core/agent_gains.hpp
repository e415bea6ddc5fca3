#pragma once
// Internal: the local and age gains, one per agent, from what each agent holds (gain.hpp gives the
// definitions). Recomputed once row k is complete and the network has delivered step k's messages,
// so that observers of row k see a(k).

#include <cstdint>
#include <span>
#include <vector>

#include "vipro/core/gain.hpp"
#include "vipro/core/graph.hpp"
#include "vipro/core/history.hpp"
#include "vipro/core/link_network.hpp"

namespace vipro::core::detail {

class AgentGains {
 public:
  explicit AgentGains(std::int32_t agents);
  // a_i(k) for every agent from x(k) and what it holds: the row x(k - delay) under the uniform
  // delay, the links' held values under a per-link network; the spread over the first `positions`
  // coordinate rows (a second-order law's velocities are not what the agents agree on). Returns
  // their mean, reported as a(k).
  double update(const GainDef& gain, const Graph& g, const History& h, std::int32_t positions, std::int64_t k,
                std::int32_t delay, const LinkState* links);
  // the spreads just computed become s_i(0) (call once, after the update at k = 0)
  void keep_initial_spread() { initial_spread_ = seen_spread_; }
  std::span<const double> gains() const { return gains_; }

 private:
  std::vector<double> gains_;           // a_i(k)   (N)
  std::vector<double> initial_spread_;  // s_i(0)   (N)
  std::vector<double> seen_spread_;     // s_i(k)   (N)
};

}  // namespace vipro::core::detail
