#pragma once
// The communication graph each step of a run really used (a radio or link_timeout makes it
// change): its working links and components every network.connectivity_every steps (and at the
// last), λ₂ at the measured steps that are multiples of max(output.every, K/500)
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

  // step k, once its exchange is done: its measurement, or null at a step not measured
  const core::Connectivity* observe(std::int64_t k, const core::LinkState& links);
  std::int64_t every() const { return every_; }
  metrics::NetworkSummary::Connectivity summary() const;

 private:
  const core::Graph& graph_;
  core::ConnectivityMeter meter_;
  std::int64_t every_, lambda2_every_, last_step_;
  std::vector<std::uint8_t> works_;
  core::Connectivity now_;
  metrics::NetworkSummary::Connectivity summary_;
  std::int64_t steps_ = 0, connected_ = 0;
  std::int32_t unresolved_in_a_row_ = 0;
};

}  // namespace vipro::sim
