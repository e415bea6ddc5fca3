#pragma once
// The communication graph each step of a run really used (a radio or link_timeout makes it
// change): its working links, components and, every max(output.every, K/500) steps, λ₂
// (core/connectivity.hpp), and their summary for metrics.json.

#include <cstdint>
#include <vector>

#include "vipro/core/connectivity.hpp"
#include "vipro/core/link_network.hpp"
#include "vipro/metrics/metrics.hpp"
#include "vipro/scene/scene.hpp"

namespace vipro::sim {

class LinkWatch {
 public:
  explicit LinkWatch(const scene::Model& m);

  // step k, once its exchange is done
  const core::Connectivity& observe(std::int64_t k, const core::LinkState& links);
  metrics::NetworkSummary::Connectivity summary() const;

 private:
  const core::Graph& graph_;
  core::ConnectivityMeter meter_;
  std::int64_t lambda2_every_, last_step_;
  std::vector<std::uint8_t> works_;
  core::Connectivity now_;
  metrics::NetworkSummary::Connectivity summary_;
  std::int64_t steps_ = 0, connected_ = 0;
  std::int32_t unresolved_in_a_row_ = 0;
};

}  // namespace vipro::sim
