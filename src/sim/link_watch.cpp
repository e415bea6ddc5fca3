#include "link_watch.hpp"

#include <algorithm>
#include <cmath>

namespace vipro::sim {

LinkWatch::LinkWatch(const scene::Model& m)
    : graph_(m.consensus.graph()),
      meter_(m.consensus.graph()),
      every_(m.consensus.def().network.connectivity_every),
      // a multiple of every_, so that λ₂ falls on measured steps (the same steps when every_ = 1)
      lambda2_every_((std::max<std::int64_t>(m.output.every, (m.steps + 499) / 500) + every_ - 1) / every_ * every_),
      last_step_(m.steps),
      works_(static_cast<std::size_t>(m.consensus.graph().edge_count())) {}

const core::Connectivity* LinkWatch::observe(std::int64_t k, const core::LinkState& links) {
  if (k % every_ != 0 && k != last_step_) return nullptr;
  works_.resize(links.links());  // a disk's links change every step
  for (std::size_t e = 0; e < works_.size(); ++e) works_[e] = links.carried[e] && (links.up == nullptr || links.up[e]) ? 1 : 0;
  // after 3 measurements in a row that did not resolve λ₂, the graphs that follow will not either:
  // the run stops paying for them (each costs the whole Lanczos budget)
  const bool with_lambda2 = graph_.agents() <= core::lambda2_max_agents && unresolved_in_a_row_ < 3 &&
                            (k % lambda2_every_ == 0 || k == last_step_);
  now_ = links.dynamic ? meter_.measure(links.graph(), links.rows_version, works_, with_lambda2) : meter_.measure(works_, with_lambda2);
  ++steps_;
  if (now_.components == 1) ++connected_;
  else if (!summary_.first_disconnection) summary_.first_disconnection = k;
  summary_.max_components = std::max(summary_.max_components, now_.components);
  if (now_.lambda2_unresolved) ++summary_.lambda2_unresolved;
  if (with_lambda2) unresolved_in_a_row_ = now_.lambda2_unresolved ? unresolved_in_a_row_ + 1 : 0;
  if (!std::isnan(now_.lambda2)) summary_.min_lambda2 = std::min(summary_.min_lambda2.value_or(now_.lambda2), now_.lambda2);
  return &now_;
}

metrics::NetworkSummary::Connectivity LinkWatch::summary() const {
  metrics::NetworkSummary::Connectivity c = summary_;
  c.every = every_;
  c.connected_fraction = steps_ > 0 ? static_cast<double>(connected_) / static_cast<double>(steps_) : 0.0;
  return c;
}

}  // namespace vipro::sim
