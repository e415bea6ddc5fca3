// The summary of a run so far (metrics.json): what the step loop measured, put together once the
// observers have seen the last row.
#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>
#include <utility>

#include "stepper.hpp"

namespace vipro::sim {

using detail::means;

namespace {

// event-triggered sending: the messages sent, and saved against a message per link every step
metrics::TriggerSummary trigger_summary(const core::Consensus& cons, const core::ConsensusState& state,
                                        const core::TriggerCounts& t, std::optional<std::int64_t> settling_step,
                                        const std::optional<std::pair<std::int64_t, std::int64_t>>& at_candidate) {
  metrics::TriggerSummary ts;
  ts.broadcasts = t.broadcasts;
  ts.messages = t.messages;
  ts.periodic_messages = (state.step() + 1) * cons.graph().edge_count();
  ts.saved_fraction = ts.periodic_messages > 0 ? 1.0 - static_cast<double>(ts.messages) / static_cast<double>(ts.periodic_messages) : 0.0;
  ts.mean_interval = t.intervals > 0 ? static_cast<double>(t.interval_sum) / static_cast<double>(t.intervals) : 0.0;
  ts.max_interval = t.interval_max;
  if (settling_step && at_candidate && at_candidate->first == *settling_step) {
    const std::int64_t periodic = (*settling_step + 1) * cons.graph().edge_count();
    ts.messages_until_settled = at_candidate->second;
    ts.saved_until_settled =
        periodic > 0 ? 1.0 - static_cast<double>(at_candidate->second) / static_cast<double>(periodic) : 0.0;
  }
  return ts;
}

// a second-order law: the velocities' spread and mean at the end
metrics::VelocitySummary velocity_summary(const core::Consensus& cons, const core::ConsensusState& state) {
  metrics::VelocitySummary v;
  v.final_spread = state.velocity_disagreement();
  for (std::int32_t c = 0; c < cons.dimensions(); ++c) {
    const auto row = state.velocity(c);
    double sum = 0.0;
    for (double x : row) sum += x;
    v.final_mean.push_back(sum / static_cast<double>(row.size()));
  }
  return v;
}

// a per-link network: the messages, their losses and the age of what the links held
metrics::NetworkSummary network_summary(const core::Consensus& cons, const core::ConsensusState& state,
                                        std::int64_t steps_run, const LinkWatch* watch) {
  metrics::NetworkSummary n;
  const core::LinkState& l = *state.links();
  if (l.dynamic) {  // a disk: the age of what the counted links held, over every step
    n.messages = l.messages_sent;
    n.lost = l.messages_lost;
    n.loss_rate = n.messages > 0 ? static_cast<double>(n.lost) / static_cast<double>(n.messages) : 0.0;
    n.max_age = l.age_peak;
    n.mean_age = l.link_steps == 0 ? 0.0 : static_cast<double>(l.age_total) / static_cast<double>(l.link_steps);
  } else {
    FixedLinkCounts c{.links = static_cast<std::int64_t>(l.links()), .messages = l.messages_sent, .lost = l.messages_lost};
    for (std::size_t e = 0; e < l.links(); ++e) {
      c.age_total += static_cast<double>(l.age_sum[e]);
      c.max_age = std::max(c.max_age, l.age_max[e]);
    }
    std::vector<std::int64_t> sent;
    if (c.links <= listed_links_max) {
      for (std::size_t e = 0; e < l.links(); ++e) sent.push_back(l.link_sent(e));
      c.from = cons.graph().neighbours();
      c.to = l.receiver;
      c.age_sum = l.age_sum;
      c.age_max = l.age_max;
      c.lost_per_link = l.lost;
      c.sent_per_link = sent;
    }
    n = fixed_link_summary(c, steps_run);
  }
  if (cons.def().network.radio.on) n.radio_blocked = l.messages_blocked;
  if (watch) n.connectivity = watch->summary();
  return n;
}

}  // namespace

metrics::NetworkSummary fixed_link_summary(const FixedLinkCounts& c, std::int64_t steps_run) {
  metrics::NetworkSummary n;
  n.messages = c.messages;
  n.lost = c.lost;
  n.loss_rate = n.messages > 0 ? static_cast<double>(n.lost) / static_cast<double>(n.messages) : 0.0;
  const double steps = static_cast<double>(std::max<std::int64_t>(1, steps_run));
  n.max_age = c.max_age;
  n.mean_age = c.links == 0 ? 0.0 : c.age_total / (steps * static_cast<double>(c.links));
  if (c.links <= listed_links_max)  // a disk's links come and go: no figures per link
    for (std::size_t e = 0; e < c.age_sum.size(); ++e) {
      const auto sent = c.sent_per_link[e];
      n.links.push_back({.from = c.from[e],
                         .to = c.to[e],
                         .mean_age = static_cast<double>(c.age_sum[e]) / steps,
                         .max_age = c.age_max[e],
                         .loss_rate = sent > 0 ? static_cast<double>(c.lost_per_link[e]) / static_cast<double>(sent) : 0.0});
    }
  return n;
}

metrics::Summary consensus_summary(const scene::Model& model, const ConsensusMeasures& m) {
  const core::Consensus& cons = model.consensus;
  metrics::Summary s;
  s.scene = model.name;
  s.agents = cons.agents();
  s.dimensions = cons.dimensions();
  std::tie(s.delay_min, s.delay_max) = cons.def().network.delay_range(cons.delay());
  s.steps = model.steps;
  s.tolerance = model.convergence.tolerance;
  s.reference = model.convergence.reference;
  s.initial_disagreement = cons.initial_disagreement();
  s.initial_mean = m.initial_mean;
  s.threshold = m.threshold;
  s.diverged = m.divergence_step.has_value();
  s.divergence_step = m.divergence_step;
  s.steps_run = s.diverged ? *s.divergence_step - 1 : m.last_step;
  s.convergence_step = m.tracker.first_hit();
  s.settling_step = s.diverged ? std::nullopt : m.tracker.settled();
  if (s.diverged) {
    s.final_disagreement = std::numeric_limits<double>::quiet_NaN();
  } else {
    s.final_disagreement = m.final_disagreement;
    s.consensus_value = m.final_mean;
    for (std::size_t c = 0; c < s.consensus_value.size(); ++c) {
      s.coordinate_drift.push_back(std::fabs(s.consensus_value[c] - s.initial_mean[c]));
      s.drift = std::fmax(s.drift, s.coordinate_drift.back());
    }
  }
  s.end = s.diverged ? metrics::RunEnd::diverged
          : m.last_step < model.steps ? metrics::RunEnd::stopped
                                      : metrics::RunEnd::completed;
  s.growth_window = m.envelope.window();
  if (!s.diverged) s.growth_rate = m.envelope.growth_rate();
  double scale = std::fmax(s.initial_disagreement, s.threshold);
  for (double mean : s.initial_mean) scale = std::fmax(scale, std::fabs(mean));
  s.verdict = metrics::classify({.diverged = s.diverged,
                                 .first_hit = s.convergence_step.has_value(),
                                 .settled = s.settling_step.has_value(),
                                 .initial_disagreement = m.leader_initial_error.value_or(s.initial_disagreement),
                                 .final_disagreement = m.leader_last_error.value_or(s.final_disagreement),
                                 .scale = scale,
                                 .early = m.envelope.early(),
                                 .late = m.envelope.late(),
                                 .measured = m.envelope.window() > 0,
                                 .irregular = irregular(model)});
  return s;
}

metrics::Summary Stepper::Impl::summary() const {
  const core::Consensus& cons = model.consensus;
  const bool diverged = divergence_step.has_value();
  metrics::Summary s = consensus_summary(
      model, {.tracker = tracker,
              .envelope = envelope,
              .threshold = threshold,
              .last_step = state.step(),
              .divergence_step = divergence_step,
              .initial_mean = means(cons, nullptr),
              .final_mean = diverged ? std::vector<double>{} : means(cons, &state),
              .final_disagreement = diverged ? 0.0 : state.disagreement(),
              .leader_initial_error = leader ? std::optional<double>(leader->initial_error()) : std::nullopt,
              .leader_last_error = leader ? std::optional<double>(leader->last_error()) : std::nullopt});
  if (robots) s.physics = robots->summary(s.end != metrics::RunEnd::completed);
  if (leader) s.leader = leader->summary();
  if (const auto t = state.trigger_counts()) s.trigger = trigger_summary(cons, state, *t, s.settling_step, messages_at_candidate);
  if (cons.order() == 2) s.velocities = velocity_summary(cons, state);
  if (cons.def().network.active()) s.network = network_summary(cons, state, s.steps_run, watch ? &*watch : nullptr);
  return s;
}

}  // namespace vipro::sim
